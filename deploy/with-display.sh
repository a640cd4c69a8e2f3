#!/usr/bin/env bash
# Runs a command with an X display: the current one if set, else a private
# Xvfb (GL then goes through Mesa's llvmpipe), and exits with the command's
# status. Not xvfb-run: under load its clean-up races the server (its temp
# folder still in use) and it exits 5 instead of the command's code.
# SIGINT and SIGTERM are passed on to the command.
set -euo pipefail
if [ -n "${DISPLAY:-}" ]; then
  exec "$@"
fi
tmp=$(mktemp -d)
server=""
cleanup() {
  [ -n "$server" ] && kill "$server" 2>/dev/null && wait "$server" 2>/dev/null
  rm -rf "$tmp"
}
trap cleanup EXIT
# -displayfd: the server picks a free display and writes its number when
# it is ready to take clients.
Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp 3>"$tmp/display" 2>"$tmp/log" &
server=$!
for _ in $(seq 200); do
  [ -s "$tmp/display" ] && break
  kill -0 "$server" 2>/dev/null || break
  sleep 0.05
done
if [ ! -s "$tmp/display" ]; then
  echo "with-display.sh: error: Xvfb did not start: $(tail -1 "$tmp/log" 2>/dev/null)" >&2
  exit 1
fi
export DISPLAY=":$(head -1 "$tmp/display")"
"$@" <&0 &
child=$!
trap 'kill -INT "$child" 2>/dev/null' INT
trap 'kill -TERM "$child" 2>/dev/null' TERM
rc=0
# A trapped signal interrupts `wait`; wait again for the command's own end.
while :; do
  wait "$child" && rc=0 || rc=$?
  kill -0 "$child" 2>/dev/null || break
done
exit "$rc"
