# Shared by the tests that run whole Mimic programs on loopback (sourced,
# after `set -euo pipefail` and setting `name` and `root`).
#   loopback_init "$@"  re-runs the calling script under deploy/with-display.sh
#                       when there is no X display (receivers render with GL);
#                       sets `data` to deploy/fetch-data.sh's folder or exits
#                       77 (skipped) without the face videos; makes `tmp`, a
#                       scratch folder, and `pids`, the started programs, which
#                       the EXIT trap stops (SIGINT, then SIGKILL after 1 s)
#                       before removing tmp; points XDG_CONFIG_HOME and
#                       XDG_CACHE_HOME into tmp so no saved user settings or
#                       cached appearances leak in.
#   loopback_setup      loopback_init without the display, for tests whose
#                       programs render nothing.
#   fail MESSAGE        prints "NAME: FAIL: MESSAGE" and exits 1.
#   free_port           prints a free UDP port on 127.0.0.1.
#   wait_exit PID [S]   waits up to S seconds (default 30) for PID, a child
#                       of the caller, to end; sets `rc` to its exit code,
#                       or 999 if it is still running.
loopback_init() {
  if [ -z "${DISPLAY:-}" ]; then exec "$root/deploy/with-display.sh" bash "$0" "$@"; fi
  loopback_setup
}
loopback_setup() {
  data=$("$root/deploy/fetch-data.sh" 2>/dev/null) || {
    echo "$name: skipped: no face videos (deploy/fetch-data.sh failed)"; exit 77; }
  tmp=$(mktemp -d)
  pids=()
  trap loopback_cleanup EXIT
  export XDG_CONFIG_HOME=$tmp/config XDG_CACHE_HOME=$tmp/cache
}
loopback_cleanup() {
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  sleep 1
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
  rm -rf "$tmp"
}
fail() { echo "$name: FAIL: $*" >&2; exit 1; }
free_port() {
  python3 -c 'import socket; s=socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}
wait_exit() {
  rc=999
  for _ in $(seq $((10 * ${2:-30}))); do
    if ! kill -0 "$1" 2>/dev/null; then
      rc=0
      wait "$1" || rc=$?
      return
    fi
    sleep 0.1
  done
}
