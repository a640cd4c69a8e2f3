#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan+UBSan, coverage on every
# library) in build-asan/, the build deploy/test.sh --sanitize shares
# (deploy/configure-sanitizer.sh), and runs each for a given time.
#   deploy/fuzz.sh [SECONDS]        default 60 s per target
#   deploy/fuzz.sh SECONDS TARGET.. only the named targets
# Each target starts from a scratch copy of tests/fuzz/corpus/<target>/ (the
# checked-in seeds are never rewritten). A crash, leak, timeout or sanitizer
# report fails the run; the input that caused it is saved under
# tests/fuzz/regressions/<target>/, which the <target>_replay CTest test (of
# the normal and the sanitizer builds) replays, so it becomes a regression test.
# Prints the number of executed inputs per target. Exits non-zero on failure.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=60
case "${1:-}" in
  -h|--help) sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  "") ;;
  *) [[ "$1" =~ ^[0-9]+$ ]] || { echo "fuzz.sh: error: SECONDS must be a whole number, got '$1'" >&2; exit 2; }
     seconds=$1; shift ;;
esac
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(codec_decoder_fuzzer profile_loader_fuzzer datagram_fuzzer handshake_fuzzer
  appearance_parser_fuzzer)

load() { cut -d' ' -f1 /proc/loadavg; }
t_build=$SECONDS load_build=$(load)
deploy/configure-sanitizer.sh asan
cmake --build build-asan -j"$(nproc)" --target "${targets[@]}"
echo "== fuzz.sh: build $((SECONDS - t_build)) s (load $load_build -> $(load))"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failed=0
summary=()
for t in "${targets[@]}"; do
  bin=build-asan/fuzz/$t
  [ -x "$bin" ] || { echo "fuzz.sh: error: $bin was not built" >&2; exit 1; }
  corpus=$work/$t
  mkdir -p "$corpus" "$work/artifacts-$t"
  cp -r tests/fuzz/corpus/"$t"/. "$corpus"/
  [ -d tests/fuzz/regressions/"$t" ] && cp -r tests/fuzz/regressions/"$t"/. "$corpus"/
  log=$work/$t.log
  echo "== $t: ${seconds} s"
  rc=0
  "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$work/artifacts-$t/" "$corpus" >"$log" 2>&1 || rc=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  execs=${execs:-0}
  if [ "$rc" -ne 0 ] || ls "$work/artifacts-$t"/* >/dev/null 2>&1; then
    failed=1
    mkdir -p tests/fuzz/regressions/"$t"
    for a in "$work/artifacts-$t"/*; do
      [ -f "$a" ] && cp "$a" tests/fuzz/regressions/"$t"/ && echo "   saved tests/fuzz/regressions/$t/$(basename "$a")"
    done
    grep -E 'ERROR|SUMMARY|runtime error' "$log" | head -20 >&2 || true
    summary+=("$t FAILED (exit $rc) after $execs execs")
  else
    # Where coverage last grew (libFuzzer's "#N NEW cov: C" lines): a
    # target whose coverage stops growing early gains little from more time.
    last_new=$(grep -E '^#[0-9]+[[:space:]]+NEW' "$log" | tail -1 | sed -E 's/^#([0-9]+).* cov: ([0-9]+).*/\1 \2/')
    summary+=("$t ok: $execs execs in ${seconds} s; coverage last grew at exec ${last_new% *} (cov ${last_new#* })")
  fi
done
echo "== fuzz summary"
printf '  %s\n' "${summary[@]}"
exit $failed
