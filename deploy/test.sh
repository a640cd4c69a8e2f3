#!/usr/bin/env bash
# Builds Mimic and runs every test: README command two.
#   deploy/test.sh              Release build in build/, all tests
#   deploy/test.sh --sanitize   clang ASan+UBSan build in build-asan/ (shared with
#                               deploy/fuzz.sh), the library tests of the
#                               input-parsing code (not gl, apps, pictures)
#   deploy/test.sh --tsan       gcc ThreadSanitizer build in build-tsan/, the net tests
#   deploy/test.sh -L LABEL     only tests with that CTest label (unit, gl, net, apps)
# Installs missing Debian packages first (deploy/install-deps.sh). GL tests
# run under xvfb-run when there is no display. Compiles through ccache when
# it is installed. Under ASan, leaks inside Mesa/X (deploy/lsan.supp, those
# libraries only) are suppressed; every other leak fails. Exits non-zero on
# any failure.
set -euo pipefail
cd "$(dirname "$0")/.."

build_dir=build
cmake_args=(-DCMAKE_BUILD_TYPE=Release)
ctest_args=()
tsan=0
asan=0
while [ $# -gt 0 ]; do
  case "$1" in
    --sanitize) build_dir=build-asan; asan=1 ;;
    --tsan) build_dir=build-tsan; tsan=1 ;;
    -L) shift; ctest_args+=(-L "$1") ;;
    -h|--help) sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "test.sh: error: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done

deploy/install-deps.sh
if command -v ccache >/dev/null; then
  cmake_args+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
load() { cut -d' ' -f1 /proc/loadavg; }
t_build=$SECONDS load_build=$(load)
if [ $asan -eq 1 ]; then
  deploy/configure-sanitizer.sh asan
elif [ $tsan -eq 1 ]; then
  deploy/configure-sanitizer.sh tsan
else
  cmake -S . -B "$build_dir" "${cmake_args[@]}" >/dev/null
fi
if [ $tsan -eq 1 ] || { [ $asan -eq 1 ] && [ ${#ctest_args[@]} -eq 0 ]; }; then
  # Only the tests a sanitizer pass is for are built (a test's CTest name is
  # its target's name; script tests have none and need none built):
  #  - TSan: the net tests, the threaded code (sender, receiver and relay io
  #    threads against the main thread). The apps-level net tests (scripts
  #    driving whole programs, GL included) stay out.
  #  - ASan+UBSan: the library tests of the code that parses input or
  #    indexes memory by it — base, codec, transport and sessions, profiles,
  #    playout, the receiver's loop, capture, tracking, calibration, the
  #    face's mesh and physics, the observer, the fuzz corpora replayed. Not
  #    the GL and apps tests (they ran under ASan with leak detection off,
  #    as llvmpipe's JIT leaks cannot be suppressed, and never reported an
  #    error: docs/robustness.md), nor the picture and report code's tests
  #    (render, viz, bitrate, the calibration screen, the video writer),
  #    whose libraries only this would build under ASan.
  if [ $tsan -eq 1 ]; then
    ctest_args=(-L net -LE apps)
  else
    ctest_args=(-LE 'gl|apps')
    skip=$(cd "$build_dir" && ctest --show-only=json-v1 | python3 -c '
import json, os, sys
root = os.getcwd()
skip = ("tests/common/render", "tests/sender/viz", "tests/sender/bitrate",
        "tests/sender/setup", "tests/receiver/output")
names = []
for t in json.load(sys.stdin)["tests"]:
    props = {p["name"]: p["value"] for p in t.get("properties", [])}
    where = os.path.relpath(props.get("WORKING_DIRECTORY", root), root)
    if where.startswith(skip):
        names.append(t["name"])
print("^(" + "|".join(names) + ")$" if names else "")')
    [ -n "$skip" ] && ctest_args+=(-E "$skip")
  fi
  mapfile -t tests < <(cd "$build_dir" && ctest -N "${ctest_args[@]}" | sed -n 's/^ *Test *#[0-9]*: *//p')
  if [ -f "$build_dir/build.ninja" ]; then
    mapfile -t known < <(ninja -C "$build_dir" -t targets all | sed -n 's/^\([^ /:]*\): phony$/\1/p')
  else
    mapfile -t known < <(cmake --build "$build_dir" --target help | sed -n 's/^\.\.\. \([^ ]*\).*/\1/p')
  fi
  # A lookup table, not `printf | grep -q` per test: under pipefail, grep -q
  # quitting at its match could fail printf with SIGPIPE, dropping the test.
  declare -A is_target=()
  for k in "${known[@]}"; do is_target[$k]=1; done
  targets=()
  for t in "${tests[@]}"; do
    [ -n "${is_target[$t]:-}" ] && targets+=("$t")
  done
  [ ${#targets[@]} -gt 0 ] || { echo "test.sh: error: no tests found for ${ctest_args[*]}" >&2; exit 1; }
  cmake --build "$build_dir" -j"$(nproc)" --target "${targets[@]}"
else
  cmake --build "$build_dir" -j"$(nproc)"
fi
echo "== test.sh: build $((SECONDS - t_build)) s (load $load_build -> $(load))"
export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/deploy/lsan.supp:print_suppressions=0}
cd "$build_dir"
# GL processes under ASan (`--sanitize -L gl`, by hand) leak blocks that
# Mesa's JIT-compiled llvmpipe code allocates, from anonymous memory no
# suppression can name: run them with ASAN_OPTIONS=detect_leaks=0.
t_tests=$SECONDS load_tests=$(load)
ctest --output-on-failure -j"$(nproc)" "${ctest_args[@]}"
echo "== test.sh: tests $((SECONDS - t_tests)) s (load $load_tests -> $(load))"
