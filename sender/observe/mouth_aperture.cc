#include "sender/observe/mouth_aperture.h"

#include <algorithm>
#include <cmath>

namespace mimic {

MouthAperture::MouthAperture(float closed)
    : closed_(std::isfinite(closed) ? std::clamp(closed, 0.0f, kMaxClosed) : 0.0f), valid_(true) {}

MouthAperture MouthAperture::FromCalibration(const std::vector<float>& mouth_open) {
  std::vector<float> v;
  v.reserve(mouth_open.size());
  for (const float m : mouth_open) {
    if (std::isfinite(m)) v.push_back(m);
  }
  if (static_cast<int>(v.size()) < kMinFrames) return MouthAperture();
  const size_t k = static_cast<size_t>(kClosedQuantile * static_cast<float>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return MouthAperture(v[k]);
}

float MouthAperture::Jaw(float mouth_open) const {
  if (!std::isfinite(mouth_open)) return 0.0f;
  return std::clamp((mouth_open - closed_) * kJawPerOpening, 0.0f, 1.0f);
}

}  // namespace mimic
