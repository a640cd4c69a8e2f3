#include "sender/observe/smile_width.h"

#include <algorithm>
#include <cmath>

#include "sender/observe/quantile.h"

namespace mimic {

SmileWidth::SmileWidth(float rest) : rest_(rest), valid_(std::isfinite(rest) && rest > 0) {}

SmileWidth SmileWidth::FromCalibration(const std::vector<float>& mouth_width) {
  const std::vector<float> v = FiniteValues(mouth_width);
  if (static_cast<int>(v.size()) < kMinFrames) return SmileWidth();
  return SmileWidth(Quantile(v, kRestQuantile));
}

float SmileWidth::Level(float width) const {
  if (!std::isfinite(width)) return 0.0f;
  return std::clamp((width - rest_) / kWidthPerZygomatic, 0.0f, 1.0f);
}

}  // namespace mimic
