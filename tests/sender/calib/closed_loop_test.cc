// Closed loop with known truth (issue must-show): calibrate automatically
// (model-driven, segments from the session script) on one clip of the
// synthetic actor, then run a different clip — head motion ±15 px, scale
// ±10 %, lighting gain ±20 %, noise σ = 4 — through the calibrated tracker
// and the decoupled mapper: activation RMSE over all 24 face controls
// ≤ 0.08, and the estimated jaw_open, smile and blink trajectories
// correlate ≥ 0.9 with the truth.
#include <gtest/gtest.h>

#include "tests/sender/calib/closed_loop_clips.h"

namespace mimic {
namespace {

constexpr double kMaxRmse = 0.08;
constexpr double kMinCorrelation = 0.9;

CalibratorOptions Options(Coupling coupling) {
  CalibratorOptions o;
  o.tracker.roi = testing::RoiOf(testing::Neutral());
  o.coupling = coupling;
  return o;
}

TEST(ClosedLoopTest, DecoupledCalibrationTracksJawSmileAndBlinks) {
  auto r = testing::RunClosedLoopClips(Options(Coupling::kDecoupled));
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const auto& v = r->calibration.result.views;
  std::printf("views: face %d, eyes %d/%d, brows %d/%d, mouth %d\n", v[0], v[1], v[2], v[3],
              v[4], v[5]);
  const testing::LoopStats& s = r->stats;
  testing::PrintStats("decoupled", s,
                      {kJawOpen, kZygomaticMajorL, kZygomaticMajorR, kFrontalisInnerL,
                       kFrontalisInnerR, kUpperEyelidL, kUpperEyelidR});
  EXPECT_EQ(s.lost, 0);
  EXPECT_LE(s.rmse, kMaxRmse);
  EXPECT_GE(s.CorrelationOf(kJawOpen), kMinCorrelation);
  EXPECT_GE(s.CorrelationOf(kZygomaticMajorL), kMinCorrelation);
  EXPECT_GE(s.CorrelationOf(kZygomaticMajorR), kMinCorrelation);
  EXPECT_GE(s.CorrelationOf(kUpperEyelidL), kMinCorrelation);
  EXPECT_GE(s.CorrelationOf(kUpperEyelidR), kMinCorrelation);
}

}  // namespace
}  // namespace mimic
