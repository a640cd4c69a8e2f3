// Quantile: the q-quantile (0..1) of a sample, the order statistic nearest
// q·(n − 1) (so 0.5 is the upper median of an even count); the calibration's
// eye openings, closed mouth and brow rests are read this way. `v` must not
// be empty: callers check their counts first.
//
// Thread-safety: a pure function.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace mimic {

inline float Quantile(std::vector<float> v, float q) {
  const size_t k = static_cast<size_t>(q * static_cast<float>(v.size() - 1) + 0.5f);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

// The finite values of `v`, in order.
inline std::vector<float> FiniteValues(const std::vector<float>& v) {
  std::vector<float> out;
  out.reserve(v.size());
  for (const float x : v) {
    if (std::isfinite(x)) out.push_back(x);
  }
  return out;
}

}  // namespace mimic
