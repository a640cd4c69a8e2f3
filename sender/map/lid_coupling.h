// LidCoupling: both eyes blink when both eyes blink. Each eye's read-out
// sees only its own window, so a blink that one eye's views catch and the
// other's miss arrives as a wink (issue 13: on cap12 one lid stayed at 0
// while the other reached 0.47). Most people's lids move together; for
// them the two lids are pulled toward their mean,
//
//   l' = m + (1 − pull) (l − m),   r' = m + (1 − pull) (r − m),   m = (l + r) / 2,
//
// which keeps the mean (what the fidelity measures read) and a real wink's
// direction, at (1 − pull) of its size. Whether a person's lids move
// together is read from the landmark teacher's labels over the
// calibration: FromLabels sets pull only when the two lids' labels
// correlate at kTogether or more over enough frames that move.
//
// Units: activations in [0, 1]. Thread-safety: a value.
#pragma once

#include <vector>

#include "common/motor/motor_set.h"

namespace mimic {

class LidCoupling {
 public:
  static constexpr float kTogether = 0.8f;  // label correlation that couples
  static constexpr float kPull = 0.7f;
  static constexpr int kMinFrames = 20;

  LidCoupling() = default;
  explicit LidCoupling(float pull) : pull_(pull) {}

  // kPull when the upper lids of `labels` correlate at kTogether or more
  // over at least kMinFrames labels (and both move); 0 otherwise.
  static LidCoupling FromLabels(const std::vector<MotorVector>& labels);

  void Apply(MotorVector* y) const;
  float pull() const { return pull_; }

 private:
  float pull_ = 0.0f;
};

}  // namespace mimic
