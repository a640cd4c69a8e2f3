#!/usr/bin/env bash
# The sender's smoothing at mimic-send's default strength, as means over the
# committed recordings (tests/data/{franck,cap12,cap13}.mimicrec), through
# mimic-bitrate (sender/bitrate/smoothing_report.h has the definitions):
#   smoothing.still_jitter_ratio   RMS frame-to-frame change on still
#                                  stretches, smoothed over unsmoothed
#   smoothing.added_lag_ms         the lag that best aligns smoothed with
#                                  unsmoothed jaw and lids (the worst of the three)
#   smoothing.kalman_*             the same for the constant-velocity Kalman
#                                  filter at the same strength (the alternative)
# Usage: deploy/bench.d/smoothing.sh OUT_DIR   (writes OUT_DIR/smoothing.json)
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:?usage: smoothing.sh OUT_DIR}
bin=build/bin/mimic-bitrate
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
recs=(franck cap12 cap13)
for r in "${recs[@]}"; do
  for f in one-euro kalman; do
    "$bin" --recording "tests/data/$r.mimicrec" --no-progress --filter $f --json "$tmp/$r.$f.json" >/dev/null
  done
done
mkdir -p "$out"
python3 - "$tmp" "$out/smoothing.json" "${recs[@]}" <<'PY'
import json, os, sys
tmp, dest, recs = sys.argv[1], sys.argv[2], sys.argv[3:]
rows = []
for f, prefix in (("one-euro", "smoothing."), ("kalman", "smoothing.kalman_")):
    js = [json.load(open(f"{tmp}/{r}.{f}.json"))["smoothing"] for r in recs]
    s = js[0]["strength"]
    for key, unit, target in (("still_jitter_ratio", "ratio", "<= 0.5"), ("added_lag_ms", "ms", "<= 20")):
        v = sum(j[key] for j in js) / len(js)
        each = ", ".join(f"{r} {j[key]:.3f}" for r, j in zip(recs, js))
        note = f"{f} at --smoothing {s}, mean over the recordings ({each})"
        if prefix == "smoothing.":
            note = "target " + target + "; " + note
        rows.append({"name": prefix + key, "value": round(v, 4), "unit": unit, "note": note})
tmpf = dest + ".tmp.%d" % os.getpid()
with open(tmpf, "w") as fh:
    json.dump(rows, fh, indent=1)
    fh.flush()
    os.fsync(fh.fileno())
os.replace(tmpf, dest)
PY
