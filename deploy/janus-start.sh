#!/usr/bin/env bash
# Starts Janus (Debian `janus`) for Mimic's browser viewer with the
# configuration in deploy/janus/: the streaming plugin's data-only
# mountpoint 17 and the HTTP API. Prints Janus's PID when the API answers.
#   deploy/janus-start.sh [--http-port 8088] [--data-port 5110] [--run DIR]
#                         [--ice-enforce LIST]
# DIR (default /tmp/mimic-janus) holds the filled-in configuration, the
# links to the plugin and transport, and janus.log. LIST (Janus's
# ice_enforce_list: interfaces or address prefixes, "127.0.0.1" for
# viewers on this machine only) limits the addresses Janus offers; by
# default it offers every interface's. Stop Janus with `kill PID`. Exits 1
# if Janus is missing or does not answer in 10 s.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
http_port=8088
data_port=5110
run=/tmp/mimic-janus
ice_enforce=
while [ $# -gt 0 ]; do
  case "$1" in
    --http-port) http_port=$2; shift ;;
    --data-port) data_port=$2; shift ;;
    --run) run=$2; shift ;;
    --ice-enforce) ice_enforce="ice_enforce_list = \"$2\""; shift ;;
    -h|--help) sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "janus-start.sh: error: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
command -v janus >/dev/null || { echo "janus-start.sh: error: janus is not installed (deploy/install-deps.sh)" >&2; exit 1; }
lib=$(dirname "$(dpkg -L janus | grep -m1 '/plugins/libjanus_streaming.so$')")
[ -d "$lib" ] || { echo "janus-start.sh: error: no streaming plugin in the janus package" >&2; exit 1; }
mkdir -p "$run"/{conf,plugins,transports,events,loggers}
ln -sf "$lib/libjanus_streaming.so" "$run/plugins/"
ln -sf "$lib/../transports/libjanus_http.so" "$run/transports/"
# RTP/ICE ports away from the data port, one range per HTTP port so two
# instances do not collide.
rtp_lo=$((20000 + (http_port % 100) * 200))
for f in janus.jcfg janus.plugin.streaming.jcfg janus.transport.http.jcfg; do
  sed -e "s|@RUN@|$run|g" -e "s|@HTTP_PORT@|$http_port|g" -e "s|@DATA_PORT@|$data_port|g" \
      -e "s|@RTP_RANGE@|$rtp_lo-$((rtp_lo + 199))|g" -e "s|@ICE_ENFORCE@|$ice_enforce|" "$here/janus/$f" > "$run/conf/$f"
done
janus -F "$run/conf" -C "$run/conf/janus.jcfg" -P "$run/plugins" -o -N -L "$run/janus.log" \
  </dev/null >/dev/null 2>&1 &
pid=$!
for _ in $(seq 100); do
  if python3 - "$http_port" <<'PY' 2>/dev/null
import json, sys, urllib.request
info = json.load(urllib.request.urlopen("http://127.0.0.1:%s/janus/info" % sys.argv[1], timeout=1))
sys.exit(0 if "janus.plugin.streaming" in info.get("plugins", {}) else 1)
PY
  then
    echo "$pid"
    exit 0
  fi
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.1
done
kill "$pid" 2>/dev/null || true
echo "janus-start.sh: error: Janus did not answer on port $http_port (see $run/janus.log)" >&2
exit 1
