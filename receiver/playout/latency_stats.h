// LatencyStats: end-to-end latency samples (capture on the sender to the
// render of the same activations here) and their percentiles. Both ends
// read CLOCK_MONOTONIC, so on one machine (loopback demo, tests) the
// difference is a true latency; across machines it is meaningless and the
// apps do not report it.
//
// Thread-safety: not thread-safe; one owner.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include "common/base/clock.h"

namespace mimic {

class LatencyStats {
 public:
  static constexpr size_t kMaxSamples = 1 << 20;  // bounded memory for long calls

  void Add(Micros sample) {
    if (samples_.size() < kMaxSamples) samples_.push_back(sample);
  }
  size_t count() const { return samples_.size(); }
  // Nearest-rank percentile in milliseconds; 0 with no samples.
  double PercentileMs(double p) const {
    if (samples_.empty()) return 0.0;
    std::vector<Micros> s = samples_;
    const size_t rank = std::min(
        s.size() - 1, static_cast<size_t>(std::max(0.0, p / 100.0 * s.size() - 1e-9)));
    std::nth_element(s.begin(), s.begin() + rank, s.end());
    return s[rank] / 1000.0;
  }

 private:
  std::vector<Micros> samples_;
};

}  // namespace mimic
