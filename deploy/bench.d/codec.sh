#!/usr/bin/env bash
# Codec metrics on the committed benchmark trajectory
# (tests/data/performance_60s.mimicrec) through mimic-bitrate:
#   codec.payload_kbps, codec.wire_kbps_ipv4, codec.wire_kbps_ipv6,
#   codec.max_abs_error            low-bitrate mode (10 frames a packet)
#   codec.latency_mode_wire_kbps_ipv4   one frame a packet
# Usage: deploy/bench.d/codec.sh OUT_DIR   (writes OUT_DIR/codec.json)
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:?usage: codec.sh OUT_DIR}
bin=build/bin/mimic-bitrate
traj=tests/data/performance_60s.mimicrec
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bin" --recording "$traj" --no-progress --frames-per-bundle 10 --json "$tmp/low.json" >/dev/null
"$bin" --recording "$traj" --no-progress --frames-per-bundle 1 --json "$tmp/latency.json" >/dev/null
mkdir -p "$out"
python3 - "$tmp/low.json" "$tmp/latency.json" "$out/codec.json" <<'PY'
import json, os, sys
low = json.load(open(sys.argv[1]))
lat = json.load(open(sys.argv[2]))
cmd = "mimic-bitrate --recording tests/data/performance_60s.mimicrec"
rows = [
    {"name": "codec.payload_kbps", "value": round(low["payload_kbps"], 4), "unit": "kbit/s",
     "note": "target <= 1.0; 10 frames/packet; " + cmd},
    {"name": "codec.wire_kbps_ipv4", "value": round(low["wire_kbps_ipv4"], 4), "unit": "kbit/s",
     "note": "target <= 4.0; FramePacket + 28 B IPv4/UDP a packet, keepalives excluded"},
    {"name": "codec.wire_kbps_ipv6", "value": round(low["wire_kbps_ipv6"], 4), "unit": "kbit/s",
     "note": "FramePacket + 48 B IPv6/UDP a packet"},
    {"name": "codec.sealed_wire_kbps_ipv4", "value": round(low["sealed_wire_kbps_ipv4"], 4),
     "unit": "kbit/s", "note": "with --key: +16 B tag and Sealed framing"},
    {"name": "codec.max_abs_error", "value": round(low["max_abs_error"], 8), "unit": "of range",
     "note": "target <= 1/256 = 0.003906"},
    {"name": "codec.latency_mode_wire_kbps_ipv4", "value": round(lat["wire_kbps_ipv4"], 4),
     "unit": "kbit/s", "note": "1 frame/packet; " + cmd + " --frames-per-bundle 1"},
]
tmp = sys.argv[3] + ".tmp.%d" % os.getpid()
with open(tmp, "w") as f:
    json.dump(rows, f, indent=1)
    f.flush()
    os.fsync(f.fileno())
os.replace(tmp, sys.argv[3])
PY
