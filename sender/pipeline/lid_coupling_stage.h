// LidCouplingStage: sender/map/lid_coupling.h as a pipeline stage, on the
// mapper's activations of every frame with a usable face (after any blend).
//
// Thread-safety: as FrameStage.
#pragma once

#include "sender/map/lid_coupling.h"
#include "sender/pipeline/frame_stage.h"

namespace mimic {

class LidCouplingStage final : public FrameStage {
 public:
  explicit LidCouplingStage(LidCoupling coupling) : coupling_(coupling) {}
  void OnMapped(const Frame& frame, const PerceptualState& state, MotorVector* y) override {
    (void)frame, (void)state;
    coupling_.Apply(y);
  }

 private:
  LidCoupling coupling_;
};

}  // namespace mimic
