#include "sender/learn/sample_store.h"

#include <limits>

namespace mimic {
namespace {

float LabelDistance2(const MotorVector& a, const MotorVector& b) {
  float d = 0;
  for (int i = 0; i < kNumControls; ++i) {
    if (i >= kNumMuscles && i != kHeadYaw && i != kHeadPitch) continue;
    const float e = a[i] - b[i];
    d += e * e;
  }
  return d;
}

}  // namespace

void SampleStore::Add(LabelledSample sample) {
  samples_.push_back(std::move(sample));
  if (static_cast<int>(samples_.size()) <= capacity_) return;
  // O(n²) over a few hundred labels: well under a millisecond on the worker.
  const int n = static_cast<int>(samples_.size());
  int worst = 0;
  float nearest_of_worst = std::numeric_limits<float>::max();
  for (int i = 0; i < n; ++i) {
    float nearest = std::numeric_limits<float>::max();
    for (int j = 0; j < n && nearest >= nearest_of_worst; ++j) {
      if (j != i) nearest = std::min(nearest, LabelDistance2(samples_[i].label, samples_[j].label));
    }
    if (nearest < nearest_of_worst) {
      nearest_of_worst = nearest;
      worst = i;
    }
  }
  samples_.erase(samples_.begin() + worst);
  ++evicted_;
}

}  // namespace mimic
