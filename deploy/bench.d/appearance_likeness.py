#!/usr/bin/python3
"""Likeness of rendered faces to the person's neutral frame (appearance.sh).

usage: appearance_likeness.py WORK_DIR OUT.json LOAD CLIP...
Each WORK_DIR/CLIP holds frame.png (as the camera gave it), personal.png,
generic.png and the observer's CSV (mimic-observe: x0,y0..x67,y67) of the
renders and of the frame doubled (frame2.csv). With
MIMIC_APPEARANCE_PICTURES=DIR, writes DIR/appearance-CLIP.png: the frame's
face | the generic face | the personalised face, each aligned on the frame.
"""
import csv
import json
import os
import sys

import numpy as np
from PIL import Image

SIGMA = 1.5  # SSIM's Gaussian window (Wang et al. 2004)


def landmarks(path):
    with open(path) as f:
        row = next(csv.DictReader(f))
    if row.get("found") not in ("1", "true"):
        raise SystemExit(f"appearance_likeness: the observer found no face in {path}")
    return np.array([[float(row[f"x{k}"]), float(row[f"y{k}"])] for k in range(68)])


def similarity(src, dst):
    """s, R, t with dst ~ s R src + t (Umeyama 1991)."""
    ms, md = src.mean(0), dst.mean(0)
    a, b = src - ms, dst - md
    u, d, vt = np.linalg.svd(b.T @ a / len(src))
    e = np.eye(2)
    if np.linalg.det(u @ vt) < 0:
        e[1, 1] = -1
    r = u @ e @ vt
    s = np.trace(np.diag(d) @ e) / (a ** 2).sum(1).mean()
    return s, r, md - s * r @ ms


def aligned(image, s, r, t, size):
    """The render resampled onto the frame's pixel grid."""
    m = np.linalg.inv(s * r)  # frame -> render
    off = -m @ t
    return image.transform(size, Image.AFFINE, (m[0, 0], m[0, 1], off[0], m[1, 0], m[1, 1], off[1]),
                           resample=Image.BICUBIC)


def blur(x):
    r = int(3 * SIGMA + 0.5)
    g = np.exp(-0.5 * (np.arange(-r, r + 1) / SIGMA) ** 2)
    g /= g.sum()
    x = np.apply_along_axis(lambda v: np.convolve(v, g, mode="valid"), 0, x)
    return np.apply_along_axis(lambda v: np.convolve(v, g, mode="valid"), 1, x)


def ssim(a, b):
    a, b = a.astype(np.float64), b.astype(np.float64)
    c1, c2 = (0.01 * 255) ** 2, (0.03 * 255) ** 2
    ma, mb = blur(a), blur(b)
    va, vb, cov = blur(a * a) - ma * ma, blur(b * b) - mb * mb, blur(a * b) - ma * mb
    m = ((2 * ma * mb + c1) * (2 * cov + c2)) / ((ma * ma + mb * mb + c1) * (va + vb + c2))
    return float(m.mean())


def main():
    work, dst, load, clips = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
    pictures = os.environ.get("MIMIC_APPEARANCE_PICTURES")
    per = {}
    bytes_all, jpeg_bytes = [], []
    for clip in clips:
        d = os.path.join(work, clip)
        frame = Image.open(os.path.join(d, "frame.png")).convert("RGB")
        q = landmarks(os.path.join(d, "frame2.csv")) / 2  # observed on the frame doubled
        iod = np.linalg.norm(q[36] - q[45])
        x0, y0 = np.floor(q.min(0)).astype(int)
        x1, y1 = np.ceil(q.max(0)).astype(int)
        box = (max(0, x0), max(0, y0), min(frame.width, x1), min(frame.height, y1))
        grey = np.asarray(frame.convert("L").crop(box))
        tiles = [frame.crop(box)]
        for kind in ("generic", "personal"):
            p = landmarks(os.path.join(d, f"{kind}.csv"))
            s, r, t = similarity(p, q)
            err = float(np.linalg.norm((s * (r @ p.T)).T + t - q, axis=1).mean() / iod)
            render = aligned(Image.open(os.path.join(d, f"{kind}.png")).convert("RGB"), s, r, t,
                             frame.size)
            tiles.append(render.crop(box))
            per[(clip, kind)] = (err, ssim(grey, np.asarray(render.convert("L").crop(box))))
        line = open(os.path.join(d, "appearance.txt")).read()
        jpeg_bytes.append(int(line.split("JPEG of ")[1].split(" ")[0]))
        bytes_all.append(int(line.split("bytes, ")[1].split(" ")[0]))
        if pictures:
            w, h = tiles[0].size
            sheet = Image.new("RGB", (3 * w, h))
            for i, tile in enumerate(tiles):
                sheet.paste(tile, (i * w, 0))
            sheet.save(os.path.join(pictures, f"appearance-{clip}.png"))
    rows = []
    note = f"label-free calibration on the first 12 s, neutral frame vs neutral render, load {load}"
    for kind, prefix in (("personal", "appearance."), ("generic", "appearance.generic_")):
        for i, (name, unit) in enumerate((("landmark_error_iod", "iod"), ("ssim", ""))):
            values = [per[(c, kind)][i] for c in clips]
            rows.append({"name": prefix + name, "value": round(float(np.mean(values)), 4),
                         "unit": unit, "note": note + "; " + ", ".join(
                             f"{c} {v:.3f}" for c, v in zip(clips, values))})
    rows.append({"name": "appearance.bytes", "value": max(bytes_all), "unit": "B",
                 "note": "largest serialised appearance; JPEG " +
                 ", ".join(f"{c} {b}" for c, b in zip(clips, jpeg_bytes)) + " B; in all " +
                 ", ".join(f"{c} {b}" for c, b in zip(clips, bytes_all)) + " B"})
    tmp = f"{dst}.tmp.{os.getpid()}"
    with open(tmp, "w") as f:
        json.dump(rows, f, indent=1)
    os.replace(tmp, dst)
    for row in rows:
        print(f"{row['name']}: {row['value']} {row['unit']}  ({row['note']})")


main()
