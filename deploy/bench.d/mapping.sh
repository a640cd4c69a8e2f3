#!/usr/bin/env bash
# Closed-loop accuracy of calibration + mapping on the synthetic actors:
# the rendered face model (tests/sender/calib/actor_clips.h; decoupled →
# accuracy.synthetic_rmse and per-control accuracy.<control>_rmse/_corr,
# full-face coupled → accuracy.full_face_*) and the still photo with drawn
# lids and jaw (closed_loop_clips.h → accuracy.still_*). Writes
# $1/mapping.json.
set -euo pipefail
cd "$(dirname "$0")/../.."
out="${1:?usage: mapping.sh OUT_DIR}"
mkdir -p "$out"
tool=build/tests/mimic-closed-loop-report
[ -x "$tool" ] || { echo "mapping.sh: $tool not built" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# The face-model actor renders with OpenGL: under Xvfb when headless.
deploy/with-display.sh "$tool" --out "$tmp/decoupled.json" >/dev/null
deploy/with-display.sh "$tool" --coupling full_face --out "$tmp/full.json" >/dev/null
"$tool" --actor still --out "$tmp/still.json" >/dev/null
python3 - "$tmp/decoupled.json" "$tmp/full.json" "$tmp/still.json" "$out/mapping.json" <<'PY'
import json, os, sys
items = []
for path in sys.argv[1:-1]:
    items += json.load(open(path))
tmp = sys.argv[-1] + ".tmp"
with open(tmp, "w") as f:
    json.dump(items, f, indent=1)
os.replace(tmp, sys.argv[-1])
PY
