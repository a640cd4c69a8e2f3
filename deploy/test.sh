#!/usr/bin/env bash
# Builds Mimic and runs every test: README command two.
#   deploy/test.sh              Release build in build/, all tests
#   deploy/test.sh --sanitize   ASan+UBSan build in build-asan/, all tests
#   deploy/test.sh --tsan       ThreadSanitizer build in build-tsan/, the net tests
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
while [ $# -gt 0 ]; do
  case "$1" in
    --sanitize) build_dir=build-asan
                cmake_args=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DMIMIC_SANITIZE=ON -DMIMIC_BUILD_BENCH=OFF) ;;
    # -Wno-tsan: GCC 12 warns that TSan does not model Boost.Asio's
    # atomic_thread_fence; it is a note about coverage, not a report.
    --tsan) build_dir=build-tsan; tsan=1
            cmake_args=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DMIMIC_TSAN=ON -DMIMIC_BUILD_BENCH=OFF
                        -DCMAKE_CXX_FLAGS=-Wno-tsan) ;;
    -L) shift; ctest_args+=(-L "$1") ;;
    -h|--help) sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "test.sh: error: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done

deploy/install-deps.sh
if command -v ccache >/dev/null; then
  cmake_args+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
cmake -S . -B "$build_dir" "${cmake_args[@]}" >/dev/null
if [ $tsan -eq 1 ]; then
  # Only the threaded code runs under TSan: the net tests (their CTest names
  # are their target names), so the GL and vision code is not rebuilt. The
  # apps-level net tests (the two-party call: scripts driving whole programs,
  # GL included) have no target of their own and stay out of this pass.
  ctest_args=(-L net -LE apps)
  mapfile -t targets < <(cd "$build_dir" && ctest -N -L net -LE apps | sed -n 's/^ *Test *#[0-9]*: *//p')
  [ ${#targets[@]} -gt 0 ] || { echo "test.sh: error: no net tests found" >&2; exit 1; }
  cmake --build "$build_dir" -j"$(nproc)" --target "${targets[@]}"
else
  cmake --build "$build_dir" -j"$(nproc)"
fi
export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/deploy/lsan.supp:print_suppressions=0}
cd "$build_dir"
if [ "$build_dir" = build-asan ] && [ ${#ctest_args[@]} -eq 0 ]; then
  # Processes that open a GL context (the gl label, and bad_input_test and
  # call_loopback_test, which start mimic-recv) leak blocks that Mesa's JIT-compiled llvmpipe
  # code allocates: their stacks end in anonymous JIT memory, so no module
  # name in deploy/lsan.supp can match them (GCC 12's LSan has no way to
  # drop indirect leaks of a suppressed one). Those run with leak detection
  # off; every ASan and UBSan error still fails them. All other tests keep
  # leak detection on.
  gl_procs='^(bad_input_test|call_loopback_test)$'
  rc=0
  ctest --output-on-failure -j"$(nproc)" -LE gl -E "$gl_procs" || rc=1
  ASAN_OPTIONS=$ASAN_OPTIONS:detect_leaks=0 ctest --output-on-failure -j"$(nproc)" -L gl || rc=1
  ASAN_OPTIONS=$ASAN_OPTIONS:detect_leaks=0 ctest --output-on-failure -R "$gl_procs" || rc=1
  exit $rc
fi
ctest --output-on-failure -j"$(nproc)" "${ctest_args[@]}"
