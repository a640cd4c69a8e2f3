# Tests mirror the source tree: tests/common/motor/ tests common/motor/, etc.
# Labels: unit (no display, no network), gl (needs a GL context; runs under
# xvfb-run when there is no display), net (real sockets on loopback),
# apps (runs the built programs).
add_subdirectory(tools)
add_subdirectory(common)
add_subdirectory(proto)
add_subdirectory(apps)
if(MIMIC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
add_subdirectory(fuzz)
add_subdirectory(sender)
add_subdirectory(receiver)
add_subdirectory(integration)
