#!/usr/bin/env bash
# The observer reads the rendered face's eyes as a landmark detector reads a
# person's: with both upper lids shut the eye aspect ratio of each eye is
# that of a closed human eye, open it is that of an open one, and it falls
# as the lids close. The end-to-end eye-closure measure (observer on the
# input against observer on the render) depends on it. Checked at 640x480,
# head and neck in view and zoomed on the face; at 360x288 with the head and
# neck in view the eye is ~23 px wide and a shut eye's line reads ~0.25
# (docs/face-model.md).
set -u
face=${1:?usage: rendered_eye_observe_test.sh MIMIC_FACE MIMIC_OBSERVE}
observe=${2:?}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
mkdir -p "$tmp/faces"
# Each render is observed on its own: the detector crops around the face it
# found in the previous frame, so in one sequence each reading would depend
# on the one before. Rows go open, half shut, shut for each view.
for view in "640x480 1" "640x480 2"; do
  set -- $view
  for lid in 0 0.5 1; do
    name="${1}_z${2}_lid${lid}"
    "$face" --size "$1" --zoom "$2" --activations "upper_eyelid_l=$lid,upper_eyelid_r=$lid" \
      --out "$tmp/faces/$name.png" >/dev/null 2>&1 ||
      { echo "FAIL: mimic-face $1 zoom $2 lid $lid"; failures=$((failures + 1)); continue; }
    "$observe" --input "$tmp/faces/$name.png" --csv "$tmp/$name.csv" --no-progress >/dev/null 2>&1 ||
      { echo "FAIL: mimic-observe $name"; failures=$((failures + 1)); continue; }
    tail -n +2 "$tmp/$name.csv" >>"$tmp/rows.csv"
    [ -f "$tmp/obs.csv" ] || head -1 "$tmp/$name.csv" >"$tmp/obs.csv"
  done
done
[ -f "$tmp/obs.csv" ] || { echo "FAIL: no observation"; exit 1; }
cat "$tmp/rows.csv" >>"$tmp/obs.csv"
python3 - "$tmp/obs.csv" <<'PY' || failures=$((failures + 1))
import csv, sys
# A closed human eye reads ~0.1-0.15 and an open one ~0.25-0.35; the bounds
# leave room for the detector's jitter between sizes.
kShutMax = 0.2
kOpenMin = 0.25
kOpenMax = 0.45
kOpenShutGap = 0.12
rows = list(csv.DictReader(open(sys.argv[1])))
views = ["640x480 zoom 1", "640x480 zoom 2"]
if len(rows) != 6 or any(r["found"] != "1" for r in rows):
    print("FAIL: face not found in every render:", [r["found"] for r in rows])
    sys.exit(1)
bad = []
for i, view in enumerate(views):
    open_, half, shut = rows[3 * i:3 * i + 3]
    for eye in ("ear_l", "ear_r"):
        o, h, s = float(open_[eye]), float(half[eye]), float(shut[eye])
        checks = [
            ("the shut eye reads closed", s <= kShutMax),
            ("the open eye reads open", kOpenMin <= o <= kOpenMax),
            ("open and shut are far apart", o - s >= kOpenShutGap),
            ("the half-closed eye reads in between", s < h < o),
        ]
        for name, ok in checks:
            if not ok:
                bad.append(f"{view} {eye}: {name} (open {o:.3f}, half {h:.3f}, shut {s:.3f})")
for b in bad:
    print("FAIL:", b)
sys.exit(1 if bad else 0)
PY
[ $failures -eq 0 ] && echo "PASS" || exit 1
