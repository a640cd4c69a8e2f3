// Test signals for the speech tests: a voiced buzz (harmonics of a 120 Hz
// pitch, falling with frequency) switched on and off like syllables, and
// the envelope correlation the issue judges a codec's output by.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace mimic {

// `syllable_hz` on/off bursts (half on, half off) of a voiced sound.
inline std::vector<int16_t> Syllables(int rate, double seconds, double syllable_hz = 3.0) {
  std::vector<int16_t> out(static_cast<size_t>(rate * seconds));
  const double kPi = 3.14159265358979;
  for (size_t i = 0; i < out.size(); ++i) {
    const double t = static_cast<double>(i) / rate;
    const double phase = std::fmod(t * syllable_hz, 1.0);
    const double env = phase < 0.5 ? std::sin(kPi * phase / 0.5) : 0.0;
    double v = 0;
    for (int h = 1; h * 120.0 < rate / 2.2; ++h) v += std::sin(2 * kPi * 120.0 * h * t) / h;
    out[i] = static_cast<int16_t>(std::clamp(6000.0 * env * v, -32000.0, 32000.0));
  }
  return out;
}

// RMS per `window` samples.
inline std::vector<double> Envelope(const std::vector<int16_t>& x, size_t window) {
  std::vector<double> env;
  for (size_t at = 0; at + window <= x.size(); at += window) {
    double s = 0;
    for (size_t i = at; i < at + window; ++i) s += static_cast<double>(x[i]) * x[i];
    env.push_back(std::sqrt(s / window));
  }
  return env;
}

// The best Pearson correlation of the two envelopes over lags 0..max_lag
// windows of `b` behind `a` (codecs delay their output).
inline double EnvelopeCorrelation(const std::vector<int16_t>& a, const std::vector<int16_t>& b,
                                  size_t window, int max_lag) {
  const std::vector<double> ea = Envelope(a, window), eb = Envelope(b, window);
  double best = -1;
  for (int lag = 0; lag <= max_lag; ++lag) {
    const size_t n = std::min(ea.size(), eb.size() > size_t(lag) ? eb.size() - lag : 0);
    if (n < 4) break;
    double ma = 0, mb = 0;
    for (size_t i = 0; i < n; ++i) ma += ea[i], mb += eb[i + lag];
    ma /= n, mb /= n;
    double sab = 0, saa = 0, sbb = 0;
    for (size_t i = 0; i < n; ++i) {
      const double da = ea[i] - ma, db = eb[i + lag] - mb;
      sab += da * db, saa += da * da, sbb += db * db;
    }
    if (saa > 0 && sbb > 0) best = std::max(best, sab / std::sqrt(saa * sbb));
  }
  return best;
}

}  // namespace mimic
