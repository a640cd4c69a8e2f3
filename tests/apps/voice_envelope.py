#!/usr/bin/env python3
"""Prints the best Pearson correlation of two WAV files' 20 ms RMS
envelopes over lags of the second behind the first (0..2 s), and that lag
in ms; "0 0" when either has no samples. Usage: voice_envelope.py IN OUT
"""
import sys
import wave

import numpy as np


def read(path):
    with wave.open(path) as w:
        x = np.frombuffer(w.readframes(w.getnframes()), dtype=np.int16).astype(float)
        return x, w.getframerate()


def envelope(x, win):
    n = len(x) // win
    return np.sqrt((x[: n * win].reshape(n, win) ** 2).mean(axis=1))


a, rate = read(sys.argv[1])
b, _ = read(sys.argv[2])
win = rate // 50
ea, eb = envelope(a, win), envelope(b, win)
best, best_lag = 0.0, 0
for lag in range(0, 100):
    n = min(len(ea), len(eb) - lag)
    if n < 10:
        break
    if ea[:n].std() == 0 or eb[lag : lag + n].std() == 0:
        continue
    c = float(np.corrcoef(ea[:n], eb[lag : lag + n])[0, 1])
    if c > best:
        best, best_lag = c, lag
print("%.3f %d" % (best, best_lag * 20))
