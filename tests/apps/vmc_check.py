#!/usr/bin/env python3
"""Checks a VMC stream as oscdump printed it against the motor recording it
was replayed from (vmc_oscdump_test.sh). Prints one line per failure and
exits 1 on any.

  vmc_check.py DUMP RECORD.vmc RECORDING.mimicrec SPEED NAMES(arkit|vrm)
"""
import math
import struct
import sys
from collections import OrderedDict

dump, record, recording, speed, names = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4]), sys.argv[5]
failures = []


def fail(msg):
    failures.append(msg)
    print("FAIL", msg)


# The recording (common/codec/motor_recording.h): header, then frames of
# u32 number, i64 time, f32 controls.
raw = open(recording, "rb").read()
magic, version, set_id, n_controls, rate_mhz, n_frames = struct.unpack_from("<8sIIIII", raw, 0)
assert magic == b"MIMICREC", "not a motor recording"
row = 12 + 4 * n_controls
rec = [struct.unpack_from("<%df" % n_controls, raw, 28 + i * row + 12) for i in range(n_frames)]
fps = rate_mhz / 1000.0
JAW, LID_L, LID_R = 0, 22, 23  # motor_set.h

# oscdump lines: "TIMETAG /path types args..."; a frame is its time tag.
frames = OrderedDict()
for line in open(dump):
    parts = line.split()
    if len(parts) < 2 or not parts[1].startswith("/VMC/"):
        continue
    frames.setdefault(parts[0], []).append(parts[1:])
if len(frames) < 30:
    fail("only %d frames reached oscdump" % len(frames))

expected = {
    "arkit": 52,
    "vrm": 11,
}[names]
series = []  # per frame: (t, {name: value})
for tag, msgs in frames.items():
    paths = [m[0] for m in msgs]
    vals = {}
    t = None
    for m in msgs:
        if m[0] == "/VMC/Ext/Blend/Val":
            name, v = m[2].strip('"'), float(m[3])
            if name in vals:
                fail("%s: %s twice" % (tag, name))
            if not 0.0 <= v <= 1.0:
                fail("%s: %s = %g outside [0, 1]" % (tag, name, v))
            vals[name] = v
        elif m[0] == "/VMC/Ext/Bone/Pos":
            if m[2] != '"Head"':
                fail("%s: bone %s" % (tag, m[2]))
            q = [float(x) for x in m[6:10]]
            if abs(math.sqrt(sum(x * x for x in q)) - 1.0) > 1e-4:
                fail("%s: Head quaternion |q| = %g" % (tag, math.sqrt(sum(x * x for x in q))))
        elif m[0] == "/VMC/Ext/T":
            t = float(m[2])
    for p in ("/VMC/Ext/Root/Pos", "/VMC/Ext/Bone/Pos", "/VMC/Ext/Blend/Apply", "/VMC/Ext/OK", "/VMC/Ext/T"):
        if paths.count(p) != 1:
            fail("%s: %d x %s" % (tag, paths.count(p), p))
    if paths.index("/VMC/Ext/Blend/Apply") < max(i for i, p in enumerate(paths) if p == "/VMC/Ext/Blend/Val"):
        fail("%s: Apply before the last Blend/Val" % tag)
    if len(vals) != expected:
        fail("%s: %d blendshape names, expected %d" % (tag, len(vals), expected))
    series.append((t, vals))
    if len(failures) > 20:
        break

# The recording file holds the same datagrams: each under 1200 bytes, as
# many frames as oscdump saw.
data = open(record, "rb").read()
off, sizes, record_tags = 0, [], set()
while off < len(data):
    (n,) = struct.unpack_from(">I", data, off)
    body = data[off + 4:off + 4 + n]
    if body[:8] != b"#bundle\0":
        fail("record: datagram at %d is not a bundle" % off)
        break
    record_tags.add(body[8:16])
    sizes.append(n)
    off += 4 + n
if max(sizes) >= 1200:
    fail("record: a datagram of %d bytes" % max(sizes))
if len(record_tags) != len(frames):
    fail("record holds %d frames, oscdump saw %d" % (len(record_tags), len(frames)))
print("frames %d, datagrams %d (%.1f a frame), largest %d bytes" %
      (len(frames), len(sizes), len(sizes) / max(1, len(frames)), max(sizes)))


def at(t):
    """The recording frame shown at receiver time t."""
    return min(len(rec) - 1, int(round(t * speed * fps)))


def corr(a, b):
    n = len(a)
    ma, mb = sum(a) / n, sum(b) / n
    sa = math.sqrt(sum((x - ma) ** 2 for x in a))
    sb = math.sqrt(sum((y - mb) ** 2 for y in b))
    return sum((x - ma) * (y - mb) for x, y in zip(a, b)) / (sa * sb) if sa and sb else 0.0


checks = [("jawOpen" if names == "arkit" else "A", JAW),
          ("eyeBlinkLeft" if names == "arkit" else "Blink_L", LID_L),
          ("eyeBlinkRight" if names == "arkit" else "Blink_R", LID_R)]
for shape, control in checks:
    out = [v.get(shape, 0.0) for _, v in series]
    truth = [rec[at(t)][control] for t, _ in series]
    c = corr(out, truth)
    print("%s vs recording control %d: correlation %.3f" % (shape, control, c))
    if c < 0.9:
        fail("%s does not follow the recording (correlation %.3f)" % (shape, c))
    # Peaks at the same frames: where the recording's control peaks above
    # 60 % of its largest value, the shape peaks within a frame of it.
    top = max(truth)
    peaks = [i for i in range(1, len(truth) - 1)
             if truth[i] > 0.6 * top and truth[i] >= truth[i - 1] and truth[i] >= truth[i + 1]]
    for i in peaks:
        window = out[max(0, i - 1):i + 2]
        if max(window) < 0.5 * max(out):
            fail("%s: no peak at frame %d (recording %.2f, shape %.2f)" % (shape, i, truth[i], max(window)))
    if not peaks:
        fail("%s: the recording has no peaks to compare" % shape)
    print("%s: %d recording peaks checked" % (shape, len(peaks)))
sys.exit(1 if failures else 0)
