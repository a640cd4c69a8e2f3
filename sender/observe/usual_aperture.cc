#include "sender/observe/usual_aperture.h"

#include <algorithm>
#include <cmath>

namespace mimic {

UsualAperture::UsualAperture(const EyeAperture& start) : start_(start), aperture_(start) {
  if (!start.valid()) return;
  Count(&hist_[0], &total_[0], start.left().half / EyeAperture::kHalfFraction, kSeedFrames);
  Count(&hist_[1], &total_[1], start.right().half / EyeAperture::kHalfFraction, kSeedFrames);
}

bool UsualAperture::Count(Histogram* h, int64_t* total, float ear, int64_t weight) {
  if (!std::isfinite(ear) || ear <= 0) return false;
  const int bin = std::min(kBins - 1, static_cast<int>(ear / kBinWidth));
  (*h)[static_cast<size_t>(bin)] += weight;
  *total += weight;
  return true;
}

void UsualAperture::Add(float ear_left, float ear_right) {
  if (!start_.valid()) return;
  const bool left = Count(&hist_[0], &total_[0], ear_left, 1);
  const bool right = Count(&hist_[1], &total_[1], ear_right, 1);
  if (!left && !right) return;
  if (++since_refresh_ < kRefreshFrames) return;
  since_refresh_ = 0;
  aperture_ = start_.WithMedians(Median(0), Median(1));
}

float UsualAperture::Median(int eye) const {
  const Histogram& h = hist_[eye];
  const int64_t half = (total_[eye] + 1) / 2;
  int64_t seen = 0;
  for (int b = 0; b < kBins; ++b) {
    seen += h[static_cast<size_t>(b)];
    if (seen >= half) return (static_cast<float>(b) + 0.5f) * kBinWidth;
  }
  return 0.f;
}

}  // namespace mimic
