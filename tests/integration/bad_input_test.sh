#!/usr/bin/env bash
# The programs meet bad input with one clear "NAME: error: ..." line and a
# non-zero exit, never a crash (signal, sanitizer report) or a hang: missing
# and corrupt videos, profiles and recordings, missing cameras, malformed and
# busy ports, out-of-range flag values. Run by CTest (label apps) with the bin
# directory; each case has a 30 s timeout.
set -u
bin=${1:?usage: bad_input_test.sh BIN_DIR}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
count=0
display=$(cd "$(dirname "$0")/../.." && pwd)/deploy/with-display.sh
# expect EXIT_CODE NAME ARGS... : the program exits with EXIT_CODE and its
# stderr contains a line starting "NAME: error: " (and matching $want_text
# if set). mimic-recv runs with a display, so the error is the input's.
expect() {
  local want=$1 name=$2; shift 2
  count=$((count + 1))
  local err rc wrap=()
  [ "$name" = mimic-recv ] && wrap=("$display")
  err=$(timeout 30 "${wrap[@]}" "$bin/$name" "$@" 2>&1 >/dev/null </dev/null); rc=$?
  if [ $rc -ne "$want" ] || ! grep -q "^$name: error: .*${want_text:-}" <<<"$err"; then
    echo "FAIL $name $*: exit $rc (want $want), stderr: $(tail -3 <<<"$err")"
    failures=$((failures + 1))
  fi
}
head -c 5000 /dev/urandom >"$tmp/garbage.mp4"
head -c 5000 /dev/urandom >"$tmp/garbage.mimicprof"
head -c 5000 /dev/urandom >"$tmp/garbage.mimicrec"
: >"$tmp/empty.mimicprof"
mkdir -p "$tmp/emptydir"
python3 - "$tmp/busy" <<'PY' &
import socket, sys, time
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("127.0.0.1", 0))
open(sys.argv[1], "w").write(str(s.getsockname()[1])); time.sleep(40)
PY
holder=$!
for _ in $(seq 50); do [ -s "$tmp/busy" ] && break; sleep 0.1; done
busy=$(cat "$tmp/busy")

# Videos, images, cameras.
expect 1 mimic-send --input "$tmp/missing.mp4" --record "$tmp/out.mimicrec"
expect 1 mimic-send --input "$tmp/garbage.mp4" --record "$tmp/out.mimicrec"
expect 1 mimic-send --input "$tmp/emptydir" --record "$tmp/out.mimicrec"
expect 1 mimic-send --input camera:97 --record "$tmp/out.mimicrec"
expect 1 mimic-send --input /dev/video97 --record "$tmp/out.mimicrec"
expect 1 mimic-calibrate --video "$tmp/garbage.mp4" --segment 0-1s=smile --out "$tmp/p.mimicprof"
# Profiles and recordings.
expect 1 mimic-send --input "$tmp/emptydir" --profile "$tmp/garbage.mimicprof" --record "$tmp/o.mimicrec"
expect 1 mimic-send --input "$tmp/emptydir" --profile "$tmp/empty.mimicprof" --record "$tmp/o.mimicrec"
expect 1 mimic-recv --replay "$tmp/garbage.mimicrec"
expect 1 mimic-recv --replay "$tmp/missing.mimicrec"
expect 1 mimic-bitrate --recording "$tmp/garbage.mimicrec" --no-progress
# Ports and peers.
expect 2 mimic-send --input "$tmp/emptydir" --peer 127.0.0.1:99999
expect 2 mimic-send --input "$tmp/emptydir" --peer nonsense
want_text="use\|bind\|listen" expect 1 mimic-recv --listen "127.0.0.1:$busy" --duration 2
expect 2 mimic-recv --listen 127.0.0.1:notaport --duration 2
expect 1 mimic-impair --listen "127.0.0.1:$busy" --target 127.0.0.1:9
expect 2 mimic-impair --listen 127.0.0.1:70000 --target 127.0.0.1:9
expect 2 mimic-impair --loss 1.5
expect 2 mimic-impair --burst-ms 500 --burst-every-ms 100
# Flag values.
expect 2 mimic-recv --fps abc
expect 2 mimic-recv --fps 0 --duration 1
expect 2 mimic-recv --size 10x10 --duration 1
kill "$holder" 2>/dev/null
echo "$((count - failures)) passed, $failures failed"
[ $failures -eq 0 ]
