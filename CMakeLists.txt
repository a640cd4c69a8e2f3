# Mimic: a real-time facial-expression codec after Darrell, Essa & Pentland
# (NIPS 1994). Top-level build: options, dependencies, module directories.
cmake_minimum_required(VERSION 3.22)
project(mimic VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MIMIC_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(MIMIC_TSAN "Build with ThreadSanitizer" OFF)
option(MIMIC_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(MIMIC_BUILD_TESTS "Build the tests" ON)
option(MIMIC_BUILD_BENCH "Build the benchmarks" ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Designated initializers that leave members at their defaults are idiomatic
# C++20; -Wextra would flag every one of them.
add_compile_options(-Wall -Wextra -Wno-missing-field-initializers)
if(MIMIC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# MIMIC_FUZZ: tests/fuzz/CMakeLists.txt instruments the libraries the fuzz
# targets link for libFuzzer's coverage.
if(MIMIC_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(Protobuf REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio objdetect video)
# The landmark observer (sender/observe) and its JSON reports.
find_package(dlib 19 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(glfw3 3.3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
if(MIMIC_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(MIMIC_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# mimic_add_test(NAME SOURCES... [LIBS ...] [LABELS ...] [XVFB])
# One GoogleTest executable registered with CTest. LABELS name the kind of
# test (unit, gl, net, slow); XVFB runs it under `xvfb-run -a` when there is
# no display, for tests that open a GL context.
function(mimic_add_test name)
  cmake_parse_arguments(T "XVFB" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  if(T_XVFB)
    add_test(NAME ${name} COMMAND ${PROJECT_SOURCE_DIR}/deploy/with-display.sh $<TARGET_FILE:${name}>)
  else()
    add_test(NAME ${name} COMMAND ${name})
  endif()
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}"
    ENVIRONMENT "MIMIC_SOURCE_DIR=${PROJECT_SOURCE_DIR};MIMIC_BIN_DIR=${CMAKE_BINARY_DIR}/bin")
endfunction()

add_subdirectory(proto)
add_subdirectory(common)
add_subdirectory(sender)
add_subdirectory(receiver)
if(MIMIC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Packaging: `cpack -G DEB` in the build directory makes mimic_<version>_amd64.deb
# with the programs below (built by this tree, not whatever is in build/bin),
# their man pages (help2man from --help and --version), the receiver's
# systemd unit, the README and docs with their pictures, and the copyright.
set(MIMIC_PROGRAMS mimic-call mimic-send mimic-recv mimic-blendshapes mimic-calibrate
  mimic-bitrate mimic-figure2 mimic-track mimic-frames mimic-face mimic-observe
  mimic-fidelity mimic-motor mimic-impair)
find_program(HELP2MAN help2man)
set(mimic_man_pages)
foreach(prog IN LISTS MIMIC_PROGRAMS)
  if(NOT TARGET ${prog})
    continue()
  endif()
  install(TARGETS ${prog} RUNTIME DESTINATION bin)
  if(HELP2MAN)
    set(page ${CMAKE_BINARY_DIR}/man/${prog}.1)
    add_custom_command(OUTPUT ${page}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/man
      COMMAND ${CMAKE_COMMAND} -E env XDG_CONFIG_HOME=${CMAKE_BINARY_DIR}/man/no-config
              ${HELP2MAN} --no-info --no-discard-stderr --section 1
              --name "part of Mimic, a real-time facial-expression codec"
              --output ${page} $<TARGET_FILE:${prog}>
      DEPENDS ${prog} VERBATIM)
    list(APPEND mimic_man_pages ${page})
  endif()
endforeach()
if(HELP2MAN)
  add_custom_target(man ALL DEPENDS ${mimic_man_pages})
  install(FILES ${mimic_man_pages} DESTINATION share/man/man1)
else()
  message(STATUS "help2man not found: no man pages (apt-get install help2man)")
endif()
install(FILES deploy/debian/copyright LICENSE DESTINATION share/doc/mimic)
install(FILES deploy/mimic-recv.service DESTINATION lib/systemd/system OPTIONAL)
install(PROGRAMS deploy/mimic-recv-service DESTINATION lib/mimic)
install(FILES README.md DESTINATION share/doc/mimic)
install(DIRECTORY docs/ DESTINATION share/doc/mimic/docs FILES_MATCHING PATTERN "*.md"
  PATTERN "*.png")
set(CPACK_PACKAGE_NAME mimic)
set(CPACK_PACKAGE_VENDOR "Mimic")
set(CPACK_PACKAGE_CONTACT "Mimic developers <mimic@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Real-time facial-expression codec: muscle activations over UDP")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# What dpkg-shlibdeps cannot see: the Haar cascades the tracker loads from
# /usr/share/opencv4/haarcascades, the ffmpeg binary the video writer runs,
# Mesa's software rasterizer (the GL driver, dlopen'ed by libGL), and the
# X server the systemd unit runs its receiver on (xvfb-run needs xauth), and
# the font the call windows draw their text with.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "opencv-data, ffmpeg, libgl1-mesa-dri, xvfb, xauth, fonts-dejavu-core")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION video)
set(CPACK_PACKAGE_FILE_NAME "mimic_${PROJECT_VERSION}_amd64")
include(CPack)
