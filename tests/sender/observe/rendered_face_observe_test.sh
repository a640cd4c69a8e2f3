#!/usr/bin/env bash
# The observer on Mimic's own rendered face (mimic-face), which the end-to-
# end fidelity measure depends on: dlib finds the face in every render, and
# its signals move with the controls that drive it, in the same sense —
# jaw_open opens the mouth, zygomatic major widens it, head_roll > 0 tilts
# the eye line clockwise, head_yaw > 0 moves the nose to the image's right;
# a talking jaw (0.3) opens the mouth without widening it, as people's
# mouths read (the lip corners are drawn in as the jaw drops).
# (The eyes have their own test, rendered_eye_observe_test.sh.)
set -u
face=${1:?usage: rendered_face_observe_test.sh MIMIC_FACE MIMIC_OBSERVE}
observe=${2:?}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
render() { "$face" --size 360x288 --activations "$2" --out "$tmp/faces/$1.png" >/dev/null 2>&1 ||
  { echo "FAIL: mimic-face $2"; failures=$((failures + 1)); }; }
mkdir -p "$tmp/faces"
render 0_neutral "jaw_open=0"
render 1_jaw "jaw_open=1"
render 2_smile "zygomatic_major_l=1,zygomatic_major_r=1"
render 3_roll "head_roll=0.3"
render 4_yaw "head_yaw=0.4"
render 5_talk "jaw_open=0.3"
"$observe" --input "$tmp/faces/*.png" --csv "$tmp/obs.csv" --no-progress >/dev/null 2>&1 ||
  { echo "FAIL: mimic-observe"; exit 1; }
python3 - "$tmp/obs.csv" <<'PY' || failures=$((failures + 1))
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
names = ["neutral", "jaw", "smile", "roll", "yaw", "talk"]
if len(rows) != len(names) or any(r["found"] != "1" for r in rows):
    print("FAIL: face not found in every render:", [r["found"] for r in rows])
    sys.exit(1)
v = {n: {k: float(r[k]) for k in ("mouth_open", "mouth_width", "roll", "yaw")} for n, r in zip(names, rows)}
checks = [
    ("jaw_open=1 opens the mouth", v["jaw"]["mouth_open"] > v["neutral"]["mouth_open"] + 0.2),
    ("zygomatic widens the mouth", v["smile"]["mouth_width"] > v["neutral"]["mouth_width"] + 0.1),
    ("head_roll=0.3 reads as roll 0.2..0.4", 0.2 < v["roll"]["roll"] < 0.4),
    ("neutral has no roll", abs(v["neutral"]["roll"]) < 0.05),
    ("head_yaw=0.4 reads as positive yaw", v["yaw"]["yaw"] > v["neutral"]["yaw"] + 0.08),
    ("jaw_open=0.3 opens the mouth", v["talk"]["mouth_open"] > v["neutral"]["mouth_open"] + 0.15),
    ("jaw_open=0.3 does not widen it", v["talk"]["mouth_width"] < v["neutral"]["mouth_width"] + 0.015),
]
bad = [name for name, ok in checks if not ok]
for name in bad:
    print("FAIL:", name, v)
sys.exit(1 if bad else 0)
PY
[ $failures -eq 0 ] && echo "PASS" || exit 1
