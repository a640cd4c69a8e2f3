#!/usr/bin/env bash
# Configures a sanitizer build directory (Ninja, ccache when installed):
#   deploy/configure-sanitizer.sh asan   build-asan/, shared by two passes:
#       deploy/fuzz.sh builds and runs the libFuzzer targets there,
#       deploy/test.sh --sanitize the library tests. clang,
#       -fsanitize=address,undefined (-fno-sanitize-recover=undefined),
#       -O2 -gline-tables-only; the libraries the fuzz targets link also get
#       libFuzzer's coverage hooks (-fsanitize=fuzzer-no-link, see
#       tests/fuzz/CMakeLists.txt). Each library is compiled once for both:
#       only the fuzz targets link libFuzzer (-fsanitize=fuzzer); the tests
#       and the corpus replays link their own mains, where the hooks are the
#       ASan runtime's no-op defaults.
#   deploy/configure-sanitizer.sh tsan   build-tsan/: gcc, -fsanitize=thread,
#       -O2 -g1 (-Wno-tsan: GCC 12 notes that TSan does not model Boost.Asio's
#       atomic_thread_fence; a note about coverage, not a report).
# Line tables instead of RelWithDebInfo's full debug info (-g): cheaper to
# compile (docs/robustness.md, CI), and reports still name file and line.
# Ninja, because under Make `cmake --build --target A B ...` builds the
# targets one after another. A directory made with another compiler or
# generator is removed first. Prints nothing on success.
set -euo pipefail
cd "$(dirname "$0")/.."

me=configure-sanitizer.sh
case "${1:-}" in
  asan) dir=build-asan; cc=clang; cxx=clang++; flags="-O2 -gline-tables-only -DNDEBUG"
        opts=(-DMIMIC_SANITIZE=ON -DMIMIC_FUZZ=ON) ;;
  tsan) dir=build-tsan; cc=gcc; cxx=g++; flags="-O2 -g1 -DNDEBUG"
        opts=(-DMIMIC_TSAN=ON -DCMAKE_CXX_FLAGS=-Wno-tsan) ;;
  -h|--help) sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  *) echo "$me: error: expected asan or tsan, got '${1:-}'" >&2; exit 2 ;;
esac
for tool in "$cxx" ninja; do
  command -v "$tool" >/dev/null || { echo "$me: error: $tool not found (deploy/install-deps.sh)" >&2; exit 1; }
done
if [ -f "$dir/CMakeCache.txt" ] &&
   ! { grep -q '^CMAKE_GENERATOR:INTERNAL=Ninja$' "$dir/CMakeCache.txt" &&
       grep -q "^CMAKE_CXX_COMPILER:[A-Z]*=\(.*/\)\{0,1\}$cxx\$" "$dir/CMakeCache.txt"; }; then
  echo "$me: $dir/ was made with another compiler or generator; removing it"
  rm -rf "$dir"
fi
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
cmake -S . -B "$dir" -G Ninja -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$flags" \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="$flags" -DMIMIC_BUILD_BENCH=OFF \
  "${opts[@]}" "${launcher[@]}" >/dev/null
