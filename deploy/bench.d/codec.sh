#!/usr/bin/env bash
# Codec metrics through mimic-bitrate, as means over the committed
# recordings of the sender's label-free output on the three real clips
# (tests/data/{franck,cap12,cap13}.mimicrec, tests/data/make_recordings.sh),
# smoothed at mimic-send's default strength as mimic-send streams them:
#   codec.payload_kbps, codec.wire_kbps_ipv4, codec.wire_kbps_ipv6,
#   codec.sealed_wire_kbps_ipv4, codec.max_abs_error (the worst)
#                                          low-bitrate mode (10 frames a packet)
#   codec.latency_mode_wire_kbps_ipv4      one frame a packet
#   codec.synthetic_payload_kbps           the scripted performance with white
#                                          jitter (tests/data/performance_60s):
#                                          a stress figure, not a target
# Usage: deploy/bench.d/codec.sh OUT_DIR   (writes OUT_DIR/codec.json)
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:?usage: codec.sh OUT_DIR}
bin=build/bin/mimic-bitrate
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
recs=(franck cap12 cap13)
for r in "${recs[@]}"; do
  "$bin" --recording "tests/data/$r.mimicrec" --no-progress --frames-per-bundle 10 \
    --json "$tmp/$r.low.json" >/dev/null
  "$bin" --recording "tests/data/$r.mimicrec" --no-progress --frames-per-bundle 1 \
    --json "$tmp/$r.latency.json" >/dev/null
done
"$bin" --recording tests/data/performance_60s.mimicrec --smoothing 0 --no-progress \
  --frames-per-bundle 10 --json "$tmp/synthetic.json" >/dev/null
mkdir -p "$out"
python3 - "$tmp" "$out/codec.json" "${recs[@]}" <<'PY'
import json, os, sys
tmp, dest, recs = sys.argv[1], sys.argv[2], sys.argv[3:]
low = [json.load(open(f"{tmp}/{r}.low.json")) for r in recs]
lat = [json.load(open(f"{tmp}/{r}.latency.json")) for r in recs]
syn = json.load(open(f"{tmp}/synthetic.json"))
mean = lambda rows, k: sum(j[k] for j in rows) / len(rows)
each = lambda rows, k, d=3: ", ".join(f"{r} {j[k]:.{d}f}" for r, j in zip(recs, rows))
cmd = "mean over mimic-bitrate --recording tests/data/{" + ",".join(recs) + "}.mimicrec"
rows = [
    {"name": "codec.payload_kbps", "value": round(mean(low, "payload_kbps"), 4), "unit": "kbit/s",
     "note": "target <= 0.5; 10 frames/packet; " + cmd + " (" + each(low, "payload_kbps") + ")"},
    {"name": "codec.wire_kbps_ipv4", "value": round(mean(low, "wire_kbps_ipv4"), 4), "unit": "kbit/s",
     "note": "target <= 1.5; compact FramePacket (v5 framing, protocol v7) + 28 B IPv4/UDP a packet, keepalives excluded (" +
             each(low, "wire_kbps_ipv4") + ")"},
    {"name": "codec.wire_kbps_ipv6", "value": round(mean(low, "wire_kbps_ipv6"), 4), "unit": "kbit/s",
     "note": "compact FramePacket + 48 B IPv6/UDP a packet"},
    {"name": "codec.sealed_wire_kbps_ipv4", "value": round(mean(low, "sealed_wire_kbps_ipv4"), 4),
     "unit": "kbit/s", "note": "with --key: sealed compact FramePacket, 16 B tag, no session id (" +
     each(low, "sealed_wire_kbps_ipv4") + ")"},
    {"name": "codec.max_abs_error", "value": round(max(j["max_abs_error"] for j in low), 8),
     "unit": "of range", "note": "the worst control of any recording, against the smoothed input"},
    {"name": "codec.latency_mode_wire_kbps_ipv4", "value": round(mean(lat, "wire_kbps_ipv4"), 4),
     "unit": "kbit/s", "note": "target <= 12; 1 frame/packet (" + each(lat, "wire_kbps_ipv4") + ")"},
    {"name": "codec.synthetic_payload_kbps", "value": round(syn["payload_kbps"], 4), "unit": "kbit/s",
     "note": "stress figure, not a target: tests/data/performance_60s.mimicrec (white jitter "
             "sigma 0.01), no smoothing, 10 frames/packet"},
]
for extra in ("max_vertex_error_mm", "max_lid_error_mm"):
    if all(extra in j for j in low):
        rows.append({"name": "codec." + extra, "value": round(max(j[extra] for j in low), 4),
                     "unit": "mm", "note": "target <= 0.25; worst frame of any recording (" +
                     each(low, extra) + ")"})
tmpf = dest + ".tmp.%d" % os.getpid()
with open(tmpf, "w") as f:
    json.dump(rows, f, indent=1)
    f.flush()
    os.fsync(f.fileno())
os.replace(tmpf, dest)
PY
