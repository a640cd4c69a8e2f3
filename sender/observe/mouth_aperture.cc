#include "sender/observe/mouth_aperture.h"

#include <algorithm>
#include <cmath>

#include "sender/observe/quantile.h"

namespace mimic {

MouthAperture::MouthAperture(float closed)
    : closed_(std::isfinite(closed) ? std::clamp(closed, 0.0f, kMaxClosed) : 0.0f), valid_(true) {}

MouthAperture MouthAperture::FromCalibration(const std::vector<float>& mouth_open) {
  const std::vector<float> v = FiniteValues(mouth_open);
  if (static_cast<int>(v.size()) < kMinFrames) return MouthAperture();
  return MouthAperture(Quantile(v, kClosedQuantile));
}

float MouthAperture::Jaw(float mouth_open) const {
  if (!std::isfinite(mouth_open)) return 0.0f;
  return std::clamp((mouth_open - closed_) * kJawPerOpening, 0.0f, 1.0f);
}

}  // namespace mimic
