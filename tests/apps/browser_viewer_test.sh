#!/usr/bin/env bash
# The browser viewer end to end with real parts: Janus (Debian janus,
# deploy/janus-start.sh) relays mimic-recv --viewer-feed's stream of a
# replayed recording to two headless Chromium browsers (Debian chromium,
# chromium-driver, python3-selenium) that load the page from a static
# server (deploy/viewer-build.sh: three.js from npm, the head as glTF);
# browser_viewer_test.py checks both draw the moving face and receive
# >= 95 % of the frames sent while they watch. Screenshots land in OUT
# (default: a temporary directory). Skips (77) without the packages.
#   browser_viewer_test.sh BIN_DIR [OUT] [--rows FILE]
set -u
bin=${1:?usage: browser_viewer_test.sh BIN_DIR [OUT] [--rows FILE]}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
for tool in janus /usr/bin/chromium /usr/bin/chromedriver npm; do
  command -v "$tool" >/dev/null || { echo "SKIP: $tool not installed (deploy/install-deps.sh)"; exit 77; }
done
/usr/bin/python3 -c 'import selenium, PIL' 2>/dev/null ||
  { echo "SKIP: python3-selenium / python3-pil not installed"; exit 77; }
tmp=$(mktemp -d)
out=${2:-$tmp}
rows=()
[ "${3:-}" = "--rows" ] && rows=(--rows "$4")
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
free_port() {  # TYPE: tcp | udp
  python3 -c "import socket,sys; s=socket.socket(socket.AF_INET, socket.SOCK_STREAM if sys.argv[1]=='tcp' else socket.SOCK_DGRAM); s.bind(('127.0.0.1', 0)); print(s.getsockname()[1])" "$1"
}
http_port=$(free_port tcp)
data_port=$(free_port udp)
page_port=$(free_port tcp)

mkdir -p "$out"
"$root/deploy/viewer-build.sh" "$tmp/viewer" "$bin" >/dev/null || { echo "FAIL viewer-build.sh"; exit 1; }
janus_pid=$("$root/deploy/janus-start.sh" --http-port "$http_port" --data-port "$data_port" \
  --run "$tmp/janus" --ice-enforce 127.0.0.1) || { echo "FAIL janus-start.sh"; exit 1; }
pids+=("$janus_pid")
(cd "$tmp/viewer" && exec python3 -m http.server "$page_port" --bind 127.0.0.1 >/dev/null 2>&1) &
pids+=($!)
# The stream runs before and while the browsers load, as a live call would.
"$bin/mimic-recv" --replay "$root/tests/data/performance_60s.mimicrec" --render=false \
  --viewer-feed "127.0.0.1:$data_port" --duration 90 2>"$tmp/recv.err" &
recv_pid=$!
pids+=("$recv_pid")
sleep 1
/usr/bin/python3 "$here/browser_viewer_test.py" \
  "http://127.0.0.1:$page_port/index.html?janus=http://127.0.0.1:$http_port/janus&mount=17" \
  "$out" "${rows[@]}"
rc=$?
[ $rc -eq 0 ] || { echo "--- janus.log"; tail -20 "$tmp/janus/janus.log"; echo "--- mimic-recv"; tail -5 "$tmp/recv.err"; }
[ $rc -eq 0 ] && echo PASS
exit $rc
