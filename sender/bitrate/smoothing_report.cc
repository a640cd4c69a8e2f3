#include "sender/bitrate/smoothing_report.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/base/status.h"

namespace mimic {
namespace {

std::vector<double> Column(const MotorRecording& r, int c) {
  std::vector<double> v;
  v.reserve(r.frames.size());
  const double range = Info(c).max - Info(c).min;
  for (const MotorFrame& f : r.frames) v.push_back(f.motor[c] / range);
  return v;
}

std::vector<double> MovingAverage(const std::vector<double>& v, int half) {
  std::vector<double> out(v.size());
  const int n = static_cast<int>(v.size());
  for (int i = 0; i < n; ++i) {
    const int lo = std::max(0, i - half), hi = std::min(n - 1, i + half);
    double s = 0;
    for (int k = lo; k <= hi; ++k) s += v[k];
    out[i] = s / (hi - lo + 1);
  }
  return out;
}

double Correlation(const std::vector<double>& a, const std::vector<double>& b, int shift) {
  // corr(a(t), b(t + shift)) over the overlap.
  const int n = static_cast<int>(a.size());
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  int m = 0;
  for (int t = std::max(0, -shift); t < n && t + shift < n; ++t) {
    const double x = a[t], y = b[t + shift];
    sa += x, sb += y, saa += x * x, sbb += y * y, sab += x * y;
    ++m;
  }
  if (m < 2) return 0;
  const double cov = sab - sa * sb / m;
  const double va = saa - sa * sa / m, vb = sbb - sb * sb / m;
  if (va <= 1e-12 || vb <= 1e-12) return 0;
  return cov / std::sqrt(va * vb);
}

// The shift (frames, sub-frame) of `smoothed` against `raw` with the best
// correlation: positive = smoothed comes later.
double BestLagFrames(const std::vector<double>& raw, const std::vector<double>& smoothed) {
  constexpr int kMaxShift = 4;
  double best = -2;
  int at = 0;
  std::vector<double> c(2 * kMaxShift + 1);
  for (int s = -kMaxShift; s <= kMaxShift; ++s) {
    c[s + kMaxShift] = Correlation(raw, smoothed, s);
    if (c[s + kMaxShift] > best) best = c[s + kMaxShift], at = s;
  }
  if (at == -kMaxShift || at == kMaxShift) return at;
  const double l = c[at - 1 + kMaxShift], m = c[at + kMaxShift], r = c[at + 1 + kMaxShift];
  const double den = l - 2 * m + r;
  return den < 0 ? at + 0.5 * (l - r) / den : at;
}

}  // namespace

MotorRecording SmoothRecording(const MotorRecording& raw, const ActivationFilterOptions& options) {
  ActivationFilter filter(options);
  MotorRecording out;
  out.frame_rate_millihz = raw.frame_rate_millihz;
  out.frames.reserve(raw.frames.size());
  for (const MotorFrame& f : raw.frames) {
    MotorFrame g = f;
    g.motor = filter.Filter(f.motor, f.capture_time_us);
    out.frames.push_back(g);
  }
  return out;
}

SmoothingReport MeasureSmoothing(const MotorRecording& raw, const MotorRecording& smoothed) {
  MIMIC_CHECK(raw.frames.size() == smoothed.frames.size());
  SmoothingReport r;
  const double fps = raw.frame_rate_millihz / 1000.0;
  const int avg_half = std::max(1, static_cast<int>(std::lround(0.1 * fps)));
  const int win_half = std::max(1, static_cast<int>(std::lround(0.3 * fps)));
  double raw_sq = 0, smooth_sq = 0;
  for (int c = 0; c < kNumControls; ++c) {
    const std::vector<double> x = Column(raw, c), y = Column(smoothed, c);
    const std::vector<double> avg = MovingAverage(x, avg_half);
    const int n = static_cast<int>(x.size());
    for (int t = 1; t < n; ++t) {
      const int lo = std::max(0, t - win_half), hi = std::min(n - 1, t + win_half);
      const auto [mn, mx] = std::minmax_element(avg.begin() + lo, avg.begin() + hi + 1);
      if (*mx - *mn > kStillBand) continue;
      raw_sq += (x[t] - x[t - 1]) * (x[t] - x[t - 1]);
      smooth_sq += (y[t] - y[t - 1]) * (y[t] - y[t - 1]);
      ++r.still_samples;
    }
  }
  if (r.still_samples > 0) {
    r.raw_still_jitter = std::sqrt(raw_sq / r.still_samples);
    r.smoothed_still_jitter = std::sqrt(smooth_sq / r.still_samples);
    if (r.raw_still_jitter > 0) r.still_jitter_ratio = r.smoothed_still_jitter / r.raw_still_jitter;
  }
  const double frame_ms = 1000.0 / fps;
  auto lag = [&](int c) { return BestLagFrames(Column(raw, c), Column(smoothed, c)) * frame_ms; };
  r.jaw_lag_ms = lag(kJawOpen);
  r.lid_left_lag_ms = lag(kUpperEyelidL);
  r.lid_right_lag_ms = lag(kUpperEyelidR);
  r.added_lag_ms = std::max({r.jaw_lag_ms, r.lid_left_lag_ms, r.lid_right_lag_ms});
  r.smile_lag_ms = std::max(lag(kZygomaticMajorL), lag(kZygomaticMajorR));
  for (int c = 0; c < kNumControls; ++c) {
    const std::vector<double> x = Column(raw, c);
    const bool moves = std::any_of(x.begin(), x.end(), [&](double v) { return v != x.front(); });
    r.lag_ms[c] = moves ? lag(c) : 0;
  }
  return r;
}

}  // namespace mimic
