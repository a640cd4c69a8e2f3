#!/usr/bin/env bash
# The call through bursts of total loss: mimic-send (franck.mp4, the call's
# defaults: 1 frame a packet) -> mimic-impair (everything dropped, both
# ways, for 200 ms of every 2 s; nothing else) -> mimic-recv (--playout
# latest, as a call's receiver), 30 s of streaming, real UDP on loopback:
#   net.burst200_max_gap_ms      the longest wait for a new frame (ReceiverStats)
#   net.burst200_recovery_ms     that wait less the burst: an upper bound of
#                                how long after a burst's end the face moved
#                                again (the wait also holds the time from the
#                                last frame before the burst to its start)
#   net.burst200_wire_kbps_ipv4  what the sender put on the wire
# Usage: deploy/bench.d/net_burst.sh OUT_DIR [SECONDS]   (writes OUT_DIR/net_burst.json)
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:?usage: net_burst.sh OUT_DIR [SECONDS]}
seconds=${2:-30}
burst_ms=200
source deploy/bench.d/impaired_call.bash
impaired_call "$seconds" --burst-ms $burst_ms --burst-every-ms 2000
mkdir -p "$out"
python3 - "$tmp" "$out/net_burst.json" "$seconds" "$burst_ms" <<'PY'
import json, os, sys
tmp, dest, seconds, burst = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
r = json.load(open(f"{tmp}/recv.json"))
imp = json.load(open(f"{tmp}/impair.json"))
wire = (imp["to_receiver_bytes"] + 28 * imp["to_receiver_datagrams"]) * 8 / 1000 / (seconds + 6)
gap = r["max_frame_gap_ms"]
note = (f"200 ms of total loss every 2 s, {seconds:.0f} s, call defaults; received {r['frames_received']}, "
        f"lost {r['frames_lost']}, late {r['frames_late']}, undecodable {r['frames_undecodable']}, "
        f"{r['frames_rendered']} renders, load {os.getloadavg()[0]:.1f}")
rows = [
    {"name": "net.burst200_max_gap_ms", "value": round(gap, 1), "unit": "ms",
     "note": f"longest wait for a new frame, at {r['max_frame_gap_at_s']:.1f} s; " + note},
    {"name": "net.burst200_recovery_ms", "value": round(gap - burst, 1), "unit": "ms",
     "note": "target <= 100; the longest wait less the burst (an upper bound of the wait after its end)"},
    {"name": "net.burst200_wire_kbps_ipv4", "value": round(wire, 3), "unit": "kbit/s",
     "note": "what the sender offered the relay, + 28 B IPv4/UDP a datagram"},
]
t = dest + ".tmp.%d" % os.getpid()
with open(t, "w") as f:
    json.dump(rows, f, indent=1)
os.replace(t, dest)
print(json.dumps(rows, indent=1))
PY
