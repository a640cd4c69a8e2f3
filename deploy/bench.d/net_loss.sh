#!/usr/bin/env bash
# The call through a bad network: mimic-send (franck.mp4, the call's
# defaults: 1 frame a packet) -> mimic-impair (30 % random loss, 0-100 ms
# jitter, 10 % reordered by 40 ms) -> mimic-recv (--playout latest, as a
# call's receiver), for 60 s of streaming, real UDP on loopback:
#   net.loss30_shown_fraction   frames that reached the face (received in time
#                               and decoded) over the frames due while the
#                               receiver ran (received, lost or late)
#   net.loss30_max_gap_ms       the longest wait for a new frame (ReceiverStats)
#   net.loss30_wire_kbps_ipv4   what the sender put on the wire, with its loss
#                               protection (every datagram it sent + 28 B each)
# Usage: deploy/bench.d/net_loss.sh OUT_DIR [SECONDS]   (writes OUT_DIR/net_loss.json)
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:?usage: net_loss.sh OUT_DIR [SECONDS]}
seconds=${2:-60}
source deploy/bench.d/impaired_call.bash
impaired_call "$seconds" --loss 0.3 --jitter-ms 100 --reorder 0.1 --seed 7
mkdir -p "$out"
python3 - "$tmp" "$out/net_loss.json" "$seconds" <<'PY'
import json, os, sys
tmp, dest, seconds = sys.argv[1], sys.argv[2], float(sys.argv[3])
r = json.load(open(f"{tmp}/recv.json"))
# The frames due while the receiver ran: every frame number from its first
# to its last (arrived in time, lost, or late).
due = r["frames_received"] + r["frames_lost"] + r["frames_late"]
# Shown: reached the face (received in time and decoded). Frames a slow
# render replaced before it drew them (frames_not_shown) are in the note:
# they are the renderer's, not the network's.
shown = r["frames_received"] - r["frames_undecodable"]
imp = json.load(open(f"{tmp}/impair.json"))
wire = (imp["to_receiver_bytes"] + 28 * imp["to_receiver_datagrams"]) * 8 / 1000 / (seconds + 6)
note = (f"30 % loss, 100 ms jitter, 10 % reordering, {seconds:.0f} s, call defaults; "
        f"due {due}, received {r['frames_received']}, lost {r['frames_lost']}, late {r['frames_late']}, "
        f"undecodable {r['frames_undecodable']}, not shown {r.get('frames_not_shown', 0)} "
        f"(replaced before a render: {r['frames_rendered']} renders in {r['seconds']:.1f} s, "
        f"render p95 {r['render_p95_ms']:.1f} ms), load {os.getloadavg()[0]:.1f}")
rows = [
    {"name": "net.loss30_shown_fraction", "value": round(shown / max(1, due), 4), "unit": "fraction",
     "note": "target >= 0.95; " + note},
    {"name": "net.loss30_max_gap_ms", "value": round(r["max_frame_gap_ms"], 1), "unit": "ms",
     "note": f"target <= 200; longest wait for a new frame, at {r['max_frame_gap_at_s']:.1f} s"},
    {"name": "net.loss30_wire_kbps_ipv4", "value": round(wire, 3), "unit": "kbit/s",
     "note": "what the sender offered the relay, keepalives and protection included, + 28 B IPv4/UDP a datagram"},
]
t = dest + ".tmp.%d" % os.getpid()
with open(t, "w") as f:
    json.dump(rows, f, indent=1)
os.replace(t, dest)
print(json.dumps(rows, indent=1))
PY
