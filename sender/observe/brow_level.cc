#include "sender/observe/brow_level.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace mimic {
namespace {

std::optional<float> Median(const std::vector<float>& x) {
  std::vector<float> v;
  for (const float f : x) {
    if (std::isfinite(f)) v.push_back(f);
  }
  if (static_cast<int>(v.size()) < BrowLevel::kMinFrames) return std::nullopt;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

BrowLevel::BrowLevel(float rest_left, float rest_right)
    : rest_left_(rest_left), rest_right_(rest_right),
      valid_(std::isfinite(rest_left) && std::isfinite(rest_right)) {}

BrowLevel BrowLevel::FromCalibration(const std::vector<float>& brow_left,
                                     const std::vector<float>& brow_right) {
  const std::optional<float> l = Median(brow_left), r = Median(brow_right);
  if (!l || !r) return BrowLevel();
  return BrowLevel(*l, *r);
}

float BrowLevel::Level(float rest, float brow) {
  if (!std::isfinite(brow)) return 0.0f;
  return std::clamp((brow - rest) / kRaisePerFrontalis, 0.0f, 1.0f);
}

}  // namespace mimic
