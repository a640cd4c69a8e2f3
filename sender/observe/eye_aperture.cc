#include "sender/observe/eye_aperture.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "sender/observe/quantile.h"

namespace mimic {
namespace {

// The eye aspect ratios worth reading: finite and positive.
std::vector<float> Finite(const std::vector<float>& v) {
  std::vector<float> out;
  for (const float x : v) {
    if (std::isfinite(x) && x > 0) out.push_back(x);
  }
  return out;
}

EyeRange WithMedian(EyeRange r, float median) {
  median = std::clamp(median, 0.8f * r.open, r.open);
  r.half = EyeAperture::kHalfFraction * median;
  r.shut = EyeAperture::kShutFraction * median;
  return r;
}

EyeRange RangeOf(const std::vector<float>& ears) {
  EyeRange r;
  r.open = std::clamp(Quantile(ears, 0.9f), EyeAperture::kMinOpen, EyeAperture::kMaxOpen);
  return WithMedian(r, Quantile(ears, 0.5f));
}

}  // namespace

EyeAperture EyeAperture::FromCalibration(const std::vector<float>& ear_left,
                                         const std::vector<float>& ear_right) {
  const std::vector<float> l = Finite(ear_left), r = Finite(ear_right);
  if (static_cast<int>(l.size()) < kMinFrames || static_cast<int>(r.size()) < kMinFrames) {
    return EyeAperture();
  }
  return EyeAperture(RangeOf(l), RangeOf(r));
}

EyeAperture EyeAperture::WithMedians(float median_left, float median_right) const {
  if (!valid_) return *this;
  return EyeAperture(WithMedian(left_, median_left), WithMedian(right_, median_right));
}

float EyeAperture::Lid(const EyeRange& range, float ear) {
  if (!std::isfinite(ear)) return 0.0f;
  if (ear >= range.half) {
    return std::clamp(0.5f * (range.open - ear) / (range.open - range.half), 0.0f, 0.5f);
  }
  return std::clamp(0.5f + 0.5f * (range.half - ear) / (range.half - range.shut), 0.5f, 1.0f);
}

float FarEyeAspectAtPitch(float pitch) {
  // Measured on the generic far face at 400x300 (mimic-face, lids 0, 0.2
  // and 0.4, five sub-pixel shifts each, mimic-observe --no-track; the
  // mean over the lids of the aspect over the aspect at pitch 0).
  static constexpr float kStep = 0.1f;
  static constexpr std::array<float, 9> kAspect = {0.836f, 0.880f, 0.928f, 0.993f, 1.0f,
                                                   0.970f, 0.855f, 0.792f, 0.510f};
  if (!std::isfinite(pitch)) return 1.0f;
  const float x = std::clamp(pitch / kStep + 4.0f, 0.0f, 8.0f);
  const int i = std::min(static_cast<int>(x), 7);
  const float t = x - static_cast<float>(i);
  return kAspect[static_cast<size_t>(i)] * (1 - t) + kAspect[static_cast<size_t>(i) + 1] * t;
}

}  // namespace mimic
