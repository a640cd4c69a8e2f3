#!/usr/bin/env bash
# The observer reads the rendered face's eyes as a landmark detector reads a
# person's: with both upper lids shut the eye aspect ratio of each eye is
# that of a closed human eye, open it is that of an open one, and it falls
# as the lids close. The end-to-end eye-closure measure (observer on the
# input against observer on the render) depends on it. Checked at 640x480,
# head and neck in view and zoomed on the face, and at 400x300, the size of
# two of the real clips (the receiver renders at the clip's size), over a
# sweep of the lids (docs/face-model.md, "The eyes to a landmark detector").
# And a pitched head's eye narrows by what the sender takes out of a
# person's (FarEyeAspectAtPitch); a head rolled as the rolled variant's
# (cap12 turned 12°) reads its lids as an upright one does (docs/observer.md,
# "A rolled head").
set -u
face=${1:?usage: rendered_eye_observe_test.sh MIMIC_FACE MIMIC_OBSERVE}
observe=${2:?}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
mkdir -p "$tmp/faces"
# A reading of one render moves by ~0.015 with a sub-pixel shift of the
# face (dlib's points are whole pixels), as much as two neighbouring lid
# levels differ near closure: each level is the mean over the face shifted
# by 0, 1/3 and 2/3 of a pixel.
# Renders are numbered in order; names.txt says what each one is.
n=0
# A view is "SIZE ZOOM PITCH ROLL LID...".
for view in "640x480 1 0 0 0 0.5 1" "640x480 2 0 0 0 0.5 1" "400x300 1 0 0 0 0.3 0.5 0.7 0.85 1" \
  "400x300 1 0 0.21 0 0.3 0.5 0.7 0.85 1" \
  "400x300 1 -0.3 0 0.2" "400x300 1 0.3 0 0.2" "400x300 1 0 0 0.2"; do
  set -- $view
  size=$1 zoom=$2 pitch=$3 roll=$4
  shift 4
  width=${size%x*}
  for lid in "$@"; do
    for offset in 0 1 2; do
      tx=$(python3 -c "print($offset / (3 * $width))")
      file=$(printf '%s/faces/%03d.png' "$tmp" $n)
      n=$((n + 1))
      echo "$size $zoom $pitch $roll $lid" >>"$tmp/names.txt"
      "$face" --size "$size" --zoom "$zoom" \
        --activations "upper_eyelid_l=$lid,upper_eyelid_r=$lid,head_pitch=$pitch,head_roll=$roll,head_tx=$tx" \
        --out "$file" >/dev/null 2>&1 ||
        { echo "FAIL: mimic-face $size zoom $zoom pitch $pitch roll $roll lid $lid"; failures=$((failures + 1)); }
    done
  done
done
# Each render observed alone (--no-track): tracking would crop each frame
# around the face found in the one before, so each reading would lean on
# the previous render's.
"$observe" --input "$tmp/faces/*.png" --csv "$tmp/obs.csv" --no-track --no-progress \
  >/dev/null 2>&1 || { echo "FAIL: mimic-observe"; exit 1; }
python3 - "$tmp/obs.csv" "$tmp/names.txt" <<'PY' || failures=$((failures + 1))
import csv, sys
from collections import defaultdict
# A closed human eye reads ~0.1-0.15 and an open one ~0.25-0.35; the bounds
# leave room for the detector's jitter between sizes.
kShutMax = 0.2
kOpenMin = 0.25
kOpenMax = 0.45
kOpenShutGap = 0.12
# Over the sweep, a level may read at most this much above the level before
# (what remains of the jitter in a mean of three shifts).
kRiseMax = 0.01
# Lids up to this level read strictly between open and shut. Beyond it the
# fissure is a sliver inside the dark lash line and a render read alone
# reads as shut already (docs/face-model.md has the sweep).
kBetweenMaxLid = 0.5
# The rolled head reads each lid level that reads between open and shut
# (up to kBetweenMaxLid) as the upright one does, to within kRolledTolerance
# (dlib fitting the rolled face as it is read the open eye 0.054 narrower;
# turned upright first, 0.017).
kRolledMaxLid = kBetweenMaxLid
kRolledTolerance = 0.04
rows = list(csv.DictReader(open(sys.argv[1])))
names = [line.split() for line in open(sys.argv[2])]
if len(rows) != len(names) or any(r["found"] != "1" for r in rows):
    print("FAIL: face not found in every render:",
          [" ".join(n) for n, r in zip(names, rows) if r["found"] != "1"])
    sys.exit(1)
ear = defaultdict(lambda: defaultdict(list))  # view -> lid -> [(left, right)]
pitched = defaultdict(list)  # pitch -> [mean of both eyes], 400x300 lid 0.2
for (size, zoom, pitch, roll, lid), r in zip(names, rows):
    both = (float(r["ear_l"]) + float(r["ear_r"])) / 2
    if lid == "0.2":
        pitched[float(pitch)].append(both)
    else:
        view = f"{size} zoom {zoom}" + (f" roll {roll}" if float(roll) else "")
        ear[view][float(lid)].append((float(r["ear_l"]), float(r["ear_r"])))
bad = []
# The sender divides a person's aspect by the far face's own narrowing at
# their pitch (sender/observe/eye_aperture.cc, FarEyeAspectAtPitch: 0.880
# at -0.3, 0.792 at +0.3); the face must still narrow so. A single lid
# level's mean of three shifts scatters by ~0.05 of the ratio.
kFarAspect = {-0.3: 0.880, 0.3: 0.792}
kFarAspectTolerance = 0.08
level = sum(pitched[0.0]) / len(pitched[0.0])
for p, want in kFarAspect.items():
    got = sum(pitched[p]) / len(pitched[p]) / level
    print(f"400x300 lid 0.2 pitch {p:+g}: aspect {got:.3f} of pitch 0's (table {want:.3f})")
    if abs(got - want) > kFarAspectTolerance:
        bad.append(f"pitch {p:+g}: the far eye's aspect {got:.3f} of pitch 0's, table {want:.3f}")
for view, by_lid in ear.items():
    lids = sorted(by_lid)
    mean = {l: [sum(e[i] for e in by_lid[l]) / len(by_lid[l]) for i in (0, 1)] for l in lids}
    print(view + ":", "  ".join(f"{l:g} {mean[l][0]:.3f}/{mean[l][1]:.3f}" for l in lids))
    for i, eye in enumerate(("ear_l", "ear_r")):
        o, s = mean[lids[0]][i], mean[lids[-1]][i]
        checks = [
            ("the shut eye reads closed", s <= kShutMax),
            ("the open eye reads open", kOpenMin <= o <= kOpenMax),
            ("open and shut are far apart", o - s >= kOpenShutGap),
        ]
        checks += [(f"lid {l:g} reads between open and shut", s < mean[l][i] < o)
                   for l in lids[1:-1] if l <= kBetweenMaxLid]
        for name, ok in checks:
            if not ok:
                bad.append(f"{view} {eye}: {name} (open {o:.3f}, shut {s:.3f})")
    both = [sum(mean[l]) / 2 for l in lids]
    if " roll " in view:
        # Near shut the rolled render's levels wander by ~0.02 with the
        # sub-pixel shifts: they are judged against the upright view instead
        # of against each other.
        upright = ear[view.split(" roll ")[0]]
        for l in lids:
            if l > kRolledMaxLid:
                continue
            u = sum(sum(e) / 2 for e in upright[l]) / len(upright[l])
            if abs(sum(mean[l]) / 2 - u) > kRolledTolerance:
                bad.append(f"{view}: lid {l:g} reads {sum(mean[l]) / 2:.3f}, upright {u:.3f}")
        continue
    for (l0, a), (l1, b) in zip(zip(lids, both), zip(lids[1:], both[1:])):
        if b > a + kRiseMax:
            bad.append(f"{view}: the eyes read wider at lid {l1:g} ({b:.3f}) than at {l0:g} ({a:.3f})")
for b in bad:
    print("FAIL:", b)
sys.exit(1 if bad else 0)
PY
[ $failures -eq 0 ] && echo "PASS" || exit 1
