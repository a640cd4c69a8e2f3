#include "sender/observe/fidelity.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mimic {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Variances below this (relative to the mean square) are a constant signal
// plus rounding, not a signal.
constexpr double kMinRelativeVariance = 1e-12;

}  // namespace

Correlation PearsonAtLag(std::span<const double> a, std::span<const double> b, int64_t lag) {
  Correlation c;
  if (lag < 0) return c;
  const int64_t n = std::min<int64_t>(a.size(), static_cast<int64_t>(b.size()) - lag);
  // Two passes (means, then centred sums): stable for signals with a large
  // offset such as a head roll of ~π.
  double sa = 0, sb = 0;
  int64_t pairs = 0;
  for (int64_t i = 0; i < n; ++i) {
    const double x = a[i], y = b[i + lag];
    if (!std::isfinite(x) || !std::isfinite(y)) continue;
    sa += x;
    sb += y;
    ++pairs;
  }
  c.pairs = pairs;
  if (pairs < kMinPairs) return c;
  const double ma = sa / pairs, mb = sb / pairs;
  double saa = 0, sbb = 0, sab = 0, qa = 0, qb = 0;
  for (int64_t i = 0; i < n; ++i) {
    const double x = a[i], y = b[i + lag];
    if (!std::isfinite(x) || !std::isfinite(y)) continue;
    saa += (x - ma) * (x - ma);
    sbb += (y - mb) * (y - mb);
    sab += (x - ma) * (y - mb);
    qa += x * x;
    qb += y * y;
  }
  if (saa <= kMinRelativeVariance * qa || sbb <= kMinRelativeVariance * qb || saa <= 0 ||
      sbb <= 0) {
    return c;
  }
  c.r = std::clamp(sab / std::sqrt(saa * sbb), -1.0, 1.0);
  c.defined = true;
  return c;
}

Correlation Pearson(std::span<const double> a, std::span<const double> b) {
  return PearsonAtLag(a, b, 0);
}

LaggedCorrelation BestLagCorrelation(std::span<const double> a, std::span<const double> b,
                                     int64_t max_lag) {
  LaggedCorrelation best;
  bool have = false;
  for (int64_t lag = 0; lag <= std::max<int64_t>(0, max_lag); ++lag) {
    const Correlation c = PearsonAtLag(a, b, lag);
    if (!c.defined) continue;
    if (!have || c.r > best.correlation.r) {
      best.correlation = c;
      best.lag = lag;
      have = true;
    }
  }
  return best;
}

int64_t BestJointLag(const std::vector<std::span<const double>>& inputs,
                     const std::vector<std::span<const double>>& outputs, int64_t max_lag) {
  int64_t best_lag = 0;
  double best_mean = -std::numeric_limits<double>::infinity();
  const size_t k = std::min(inputs.size(), outputs.size());
  if (k == 0) return 0;
  for (int64_t lag = 0; lag <= std::max<int64_t>(0, max_lag); ++lag) {
    double sum = 0;
    for (size_t j = 0; j < k; ++j) {
      const Correlation c = PearsonAtLag(inputs[j], outputs[j], lag);
      sum += c.defined ? c.r : 0.0;
    }
    if (sum / k > best_mean) {
      best_mean = sum / k;
      best_lag = lag;
    }
  }
  return best_lag;
}

double FiniteMedian(std::span<const double> x) {
  std::vector<double> v;
  v.reserve(x.size());
  for (double d : x)
    if (std::isfinite(d)) v.push_back(d);
  if (v.empty()) return kNaN;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  if (v.size() % 2 == 1) return v[mid];
  const double hi = v[mid];
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + mid));
}

std::vector<double> SampleNearest(std::span<const double> times, std::span<const double> values,
                                  std::span<const double> query_times, double max_gap_s) {
  std::vector<double> out(query_times.size(), kNaN);
  const size_t n = std::min(times.size(), values.size());
  if (n == 0) return out;
  const auto begin = times.begin(), end = times.begin() + n;
  for (size_t q = 0; q < query_times.size(); ++q) {
    const double t = query_times[q];
    const auto it = std::lower_bound(begin, end, t);
    size_t best = n;
    double gap = std::numeric_limits<double>::infinity();
    if (it != end) {
      best = it - begin;
      gap = *it - t;
    }
    if (it != begin && t - *(it - 1) <= gap) {
      best = (it - 1) - begin;
      gap = t - *(it - 1);
    }
    if (best < n && gap <= max_gap_s) out[q] = values[best];
  }
  return out;
}

std::vector<Event> Runs(const std::vector<bool>& on) {
  std::vector<Event> events;
  for (int64_t i = 0; i < static_cast<int64_t>(on.size()); ++i) {
    if (!on[i]) continue;
    if (!events.empty() && events.back().last == i - 1) {
      events.back().last = i;
    } else {
      events.push_back({i, i});
    }
  }
  return events;
}

std::vector<bool> ObserverBlinkFrames(std::span<const double> mean_ear, double ratio) {
  const double threshold = ratio * FiniteMedian(mean_ear);
  std::vector<bool> on(mean_ear.size(), false);
  if (!std::isfinite(threshold)) return on;
  for (size_t i = 0; i < mean_ear.size(); ++i) {
    on[i] = std::isfinite(mean_ear[i]) && mean_ear[i] < threshold;
  }
  return on;
}

std::vector<bool> FramesAbove(std::span<const double> x, double threshold) {
  std::vector<bool> on(x.size(), false);
  for (size_t i = 0; i < x.size(); ++i) on[i] = std::isfinite(x[i]) && x[i] > threshold;
  return on;
}

EventMatch MatchEvents(const std::vector<Event>& observed, const std::vector<Event>& produced,
                       int64_t tolerance_frames) {
  EventMatch m;
  m.observed = static_cast<int64_t>(observed.size());
  m.produced = static_cast<int64_t>(produced.size());
  std::vector<bool> used(produced.size(), false);
  size_t start = 0;
  for (const Event& o : observed) {
    // Produced events wholly before this one (and the tolerance) can match
    // no later observed event either: runs are sorted and disjoint.
    while (start < produced.size() && produced[start].last + tolerance_frames < o.first) ++start;
    for (size_t j = start; j < produced.size(); ++j) {
      const Event& p = produced[j];
      if (p.first - tolerance_frames > o.last) break;
      if (used[j]) continue;
      used[j] = true;
      ++m.matched;
      break;
    }
  }
  m.precision = m.produced > 0 ? static_cast<double>(m.matched) / m.produced : 1.0;
  m.recall = m.observed > 0 ? static_cast<double>(m.matched) / m.observed : 1.0;
  m.f1 = m.observed + m.produced > 0 ? 2.0 * m.matched / (m.observed + m.produced) : 1.0;
  return m;
}

}  // namespace mimic
