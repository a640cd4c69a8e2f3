#!/usr/bin/env bash
# mimic-recv --vmc drives a real OSC client: oscdump (liblo-tools) receives
# the VMC stream of a replayed recording (the committed scripted
# performance, blinks and speech), and vmc_check.py checks every frame
# against the recording: one time tag per frame, all 52 ARKit names (or the
# 11 VRM presets) once each, values in [0, 1], a unit Head quaternion,
# Apply after the values, datagrams under 1200 bytes (from the --vmc-record
# file written alongside), and jawOpen / eyeBlink* peaking at the
# recording's jaw and blink frames. A bad --vmc or --vmc-names is one
# error line and exit 2 (docs/exit-codes.md).
set -u
bin=${1:?usage: vmc_oscdump_test.sh BIN_DIR}
here=$(cd "$(dirname "$0")" && pwd)
recording=$here/../data/performance_60s.mimicrec
command -v oscdump >/dev/null || { echo "SKIP: oscdump not installed (liblo-tools)"; exit 77; }
tmp=$(mktemp -d)
dump_pid=
trap '[ -n "$dump_pid" ] && kill "$dump_pid" 2>/dev/null; rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL $*"; failures=$((failures + 1)); }

free_port() { python3 -c 'import socket; s=socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }

run() {  # run NAMES SPEED DURATION
  local names=$1 speed=$2 duration=$3 port
  port=$(free_port)
  oscdump -L "$port" > "$tmp/$names.dump" 2>"$tmp/$names.dump.err" &
  dump_pid=$!
  sleep 0.3
  if ! "$bin/mimic-recv" --replay "$recording" --speed "$speed" --duration "$duration" \
      --render=false --vmc "127.0.0.1:$port" --vmc-names "$names" \
      --vmc-record "$tmp/$names.vmc" 2>"$tmp/$names.err"; then
    fail "$names: mimic-recv: $(tail -1 "$tmp/$names.err")"
  fi
  sleep 0.3
  kill "$dump_pid"; wait "$dump_pid" 2>/dev/null; dump_pid=
  python3 "$here/vmc_check.py" "$tmp/$names.dump" "$tmp/$names.vmc" "$recording" "$speed" \
    "$names" || fail "$names: the stream does not match the recording"
}

run arkit 3 7
run vrm 3 3

# Bad addresses and names: one line, exit 2 (docs/exit-codes.md).
for args in "--vmc nowhere:1" "--vmc 127.0.0.1:99999" "--vmc-names blender --vmc 127.0.0.1"; do
  # shellcheck disable=SC2086
  "$bin/mimic-recv" --replay "$recording" --render=false $args >"$tmp/out" 2>"$tmp/err"
  rc=$?
  [ "$rc" -eq 2 ] || fail "'$args': exit $rc, expected 2"
  [ "$(wc -l <"$tmp/err")" -eq 1 ] || fail "'$args': $(wc -l <"$tmp/err") error lines"
done
[ $failures -eq 0 ] && echo "PASS" || exit 1
