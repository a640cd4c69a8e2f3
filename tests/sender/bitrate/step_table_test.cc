// The committed perceptual table (common/codec/perceptual_steps.h) is the
// one the face model gives: regenerate it with mimic-steps when the face
// changes (this test names the command).
#include "sender/bitrate/step_table.h"

#include <gtest/gtest.h>

#include "common/codec/motor_codec.h"
#include "common/codec/perceptual_steps.h"

namespace mimic {
namespace {

TEST(StepTableTest, TheCommittedTableIsTheFaceModels) {
  const StepTable t = ComputeStepTable();
  for (int c = 0; c < kNumControls; ++c) {
    EXPECT_NEAR(t.gain_mm[c], kPerceptualGainMm[c], 1e-3)
        << Info(c).name << ": regenerate: build/bin/mimic-steps > common/codec/perceptual_steps.h";
    EXPECT_EQ(t.levels[c], kPerceptualLevels[c]) << Info(c).name;
    EXPECT_NEAR(t.dead_zone[c], kPerceptualDeadZone[c], 1e-6) << Info(c).name;
  }
  EXPECT_DOUBLE_EQ(kPerceptualStepMm, kStepMm);
  EXPECT_DOUBLE_EQ(kPerceptualDeadZoneMm, kDeadZoneMm);
}

// The jaw and the lids move the surface more than a corrugator, so they
// get finer steps; no face control's step moves a vertex by more than
// kStepMm.
TEST(StepTableTest, StepsFollowHowFarEachControlMovesTheSurface) {
  const StepTable t = ComputeStepTable();
  EXPECT_GT(t.levels[kJawOpen], t.levels[kCorrugatorL]);
  EXPECT_GT(t.levels[kUpperEyelidL], t.levels[kOrbicularisOculiL]);
  for (int c = 0; c < kNumMuscles; ++c) {
    const double range = double{Info(c).max} - Info(c).min;
    if (t.levels[c] > kMinLevels) {
      EXPECT_LE(range / t.levels[c] * t.gain_mm[c], kStepMm + 1e-9);
    }
  }
}

}  // namespace
}  // namespace mimic
