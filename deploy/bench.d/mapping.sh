#!/usr/bin/env bash
# Closed-loop accuracy of calibration + mapping on the synthetic actor
# (tests/sender/calib/closed_loop_clips.h): writes $1/mapping.json with
# accuracy.synthetic_rmse and per-control RMSE / correlation, decoupled
# and full-face coupled.
set -euo pipefail
cd "$(dirname "$0")/../.."
out="${1:?usage: mapping.sh OUT_DIR}"
mkdir -p "$out"
tool=build/tests/mimic-closed-loop-report
[ -x "$tool" ] || { echo "mapping.sh: $tool not built" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$tool" --out "$tmp/decoupled.json" >/dev/null
"$tool" --coupling full_face --out "$tmp/full.json" >/dev/null
python3 - "$tmp/decoupled.json" "$tmp/full.json" "$out/mapping.json" <<'PY'
import json, os, sys
items = json.load(open(sys.argv[1])) + json.load(open(sys.argv[2]))
tmp = sys.argv[3] + ".tmp"
with open(tmp, "w") as f:
    json.dump(items, f, indent=1)
os.replace(tmp, sys.argv[3])
PY
