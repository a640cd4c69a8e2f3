#include "sender/observe/brow_level.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "sender/observe/quantile.h"

namespace mimic {
namespace {

std::optional<float> Median(const std::vector<float>& x) {
  const std::vector<float> v = FiniteValues(x);
  if (static_cast<int>(v.size()) < BrowLevel::kMinFrames) return std::nullopt;
  return Quantile(v, 0.5f);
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
