// BrowLevel: how far a person's brows are raised, from the observer's brow
// raise (observation.h: the brow's height over the eye line, in IOD), as a
// level for the far face's frontalis on that side:
//
//   level = clamp((brow − rest) / kRaisePerFrontalis, 0, 1)
//
// with `rest` the person's usual brow height, the median over the
// calibration's frames, per side. kRaisePerFrontalis is what the far face's
// brows rise per unit of all four frontalis controls: mimic-face at 0,
// 0.25, 0.5, 0.75 read 0.249, 0.269, 0.293, 0.322 by mimic-observe
// --no-track (0.097 a unit); people's brows rose 0.04–0.05 over their
// median (the 95th percentile) on the real clips.
//
// The level sets how high a side's frontalis stand, not their shape: the
// views' read-out still says which of inner and outer rises more
// (ObservedFaceStage moves both by the same amount).
//
// Units: brow raises in IOD; levels are activations in [0, 1].
// Thread-safety: a value.
#pragma once

#include <vector>

namespace mimic {

class BrowLevel {
 public:
  static constexpr float kRaisePerFrontalis = 0.097f;
  static constexpr int kMinFrames = 20;

  BrowLevel() = default;
  BrowLevel(float rest_left, float rest_right);

  // From the brow raises of the calibration's frames (subject's left and
  // right; NaNs skipped); not valid() when either side has fewer than
  // kMinFrames readings.
  static BrowLevel FromCalibration(const std::vector<float>& brow_left,
                                   const std::vector<float>& brow_right);

  bool valid() const { return valid_; }
  float rest_left() const { return rest_left_; }
  float rest_right() const { return rest_right_; }
  // 0 for a non-finite reading.
  float Left(float brow) const { return Level(rest_left_, brow); }
  float Right(float brow) const { return Level(rest_right_, brow); }

 private:
  static float Level(float rest, float brow);

  float rest_left_ = 0, rest_right_ = 0;
  bool valid_ = false;
};

}  // namespace mimic
