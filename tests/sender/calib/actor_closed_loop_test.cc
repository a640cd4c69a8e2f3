// Closed loop on the rendered face-model actor (perception's synthetic
// actor: FaceModel + headless renderer, ground truth per frame). Calibrate
// model-driven on one clip made of the face presets, then run a different
// performance with head motion ±15 px, scale ±10 %, lighting gain ±20 % and
// noise σ = 4 through tracker + decoupled mapper: activation RMSE over all
// 24 face controls ≤ 0.08 and correlation ≥ 0.9 for jaw_open, smile and
// blink trajectories.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "common/face/expressions.h"
#include "tests/sender/calib/actor_clips.h"
#include "tests/sender/calib/closed_loop.h"
#include "tests/sender/track/synthetic_actor.h"

namespace mimic {
namespace {

using testing::Blink;
using testing::CalibrationFrame;
using testing::kFps;
using testing::Preset;
using testing::Session;
using testing::TestFrame;

constexpr double kMaxRmse = 0.08;
constexpr double kMinCorrelation = 0.9;

TEST(ActorClosedLoopTest, DecoupledCalibrationTracksJawSmileAndBlinks) {
  const ModelDrivenSession session = Session();
  auto calib = testing::MakeSyntheticActor([&](int64_t i) { return CalibrationFrame(session, i); },
                                           static_cast<int64_t>(session.duration_s() * kFps), 11);
  ASSERT_NE(calib, nullptr);
  auto first = calib->Render(CalibrationFrame(session, 0));
  ASSERT_TRUE(first.ok() && first->truth);
  CalibratorOptions o;
  o.tracker.roi = testing::RoiAround(first->truth->pose.tx, first->truth->pose.ty);
  auto run = testing::CalibrateModelDriven(*calib, session, o);
  ASSERT_TRUE(run.ok()) << run.status().ToString();
  const auto& v = run->result.views;
  std::printf("views: face %d, eyes %d/%d, brows %d/%d, mouth %d\n", v[0], v[1], v[2], v[3],
              v[4], v[5]);
  auto test = testing::MakeSyntheticActor(TestFrame, 360, 99);
  ASSERT_NE(test, nullptr);
  auto stats = testing::RunClosedLoop(*test, run->calibrator->tracker(), run->result.mapper);
  ASSERT_TRUE(stats.ok()) << stats.status().ToString();
  testing::PrintStats("face-model actor, decoupled", *stats,
                      {kJawOpen, kZygomaticMajorL, kZygomaticMajorR, kFrontalisInnerL,
                       kUpperEyelidL, kUpperEyelidR});
  EXPECT_EQ(stats->lost, 0);
  EXPECT_LE(stats->rmse, kMaxRmse);
  EXPECT_GE(stats->CorrelationOf(kJawOpen), kMinCorrelation);
  EXPECT_GE(stats->CorrelationOf(kZygomaticMajorL), kMinCorrelation);
  EXPECT_GE(stats->CorrelationOf(kUpperEyelidL), kMinCorrelation);
  EXPECT_GE(stats->CorrelationOf(kUpperEyelidR), kMinCorrelation);
}

// The paper's wink case on the face model: trained only on both eyes open
// and both closed; then the left, then the right eye alone closes.
struct WinkResult {
  float winking = 0, other = 0;
};

WinkResult RunWink(Coupling coupling) {
  SessionOptions so;
  so.countdown_s = 0.4;
  so.hold_s = 0.8;
  so.settle_s = 0.2;
  const ModelDrivenSession session = *ModelDrivenSession::Create(
      {{"open", Preset("neutral")}, {"closed", Blink()}, {"open", Preset("neutral")},
       {"closed", Blink()}},
      so);
  auto calib = testing::MakeSyntheticActor([&](int64_t i) { return CalibrationFrame(session, i); },
                                           static_cast<int64_t>(session.duration_s() * kFps), 5);
  if (!calib) return {};
  auto first = calib->Render(CalibrationFrame(session, 0));
  CalibratorOptions o;
  o.tracker.roi = testing::RoiAround(first->truth->pose.tx, first->truth->pose.ty);
  o.coupling = coupling;
  auto run = testing::CalibrateModelDriven(*calib, session, o);
  EXPECT_TRUE(run.ok()) << run.status().ToString();
  if (!run.ok()) return {};
  auto test = testing::MakeSyntheticActor(
      [](int64_t i) {
        ActorFrame f;
        f.noise_sigma = 2;
        f.y[kHeadTx] = 4.0f / 320 * std::sin(i * 0.1f);
        if (i >= 10 && i < 40) f.y[kUpperEyelidL] = 1;
        if (i >= 60 && i < 90) f.y[kUpperEyelidR] = 1;
        return f;
      },
      100, 6);
  if (!test) return {};
  Tracker& tracker = run->calibrator->tracker();
  tracker.set_learning(false);
  WinkResult w;
  int n = 0;
  for (int64_t i = 0; i < 100; ++i) {
    auto frame = test->Next();
    EXPECT_TRUE(frame.ok());
    auto state = tracker.Process(*frame);
    EXPECT_TRUE(state.ok() && state->face_found) << "frame " << i;
    MotorVector y;
    EXPECT_TRUE(run->result.mapper.Map(*state, &y).ok());
    const bool left = i >= 15 && i < 40, right = i >= 65 && i < 90;
    if (!left && !right) continue;
    w.winking += left ? y[kUpperEyelidL] : y[kUpperEyelidR];
    w.other += left ? y[kUpperEyelidR] : y[kUpperEyelidL];
    ++n;
  }
  w.winking /= n;
  w.other /= n;
  std::printf("face-model wink, %s: winking lid %.3f, other lid %.3f\n", CouplingName(coupling),
              w.winking, w.other);
  return w;
}

TEST(ActorWinkTest, DecoupledEyesLetOneEyeClose) {
  const WinkResult w = RunWink(Coupling::kDecoupled);
  EXPECT_GE(w.winking, 0.7f);
  EXPECT_LE(w.other, 0.2f);
}

TEST(ActorWinkTest, FullCouplingMovesBothLidsTogether) {
  const WinkResult w = RunWink(Coupling::kFullFace);
  EXPECT_GT(w.other, 0.2f);
  EXPECT_NEAR(w.winking, w.other, 0.1f);
  EXPECT_LT(w.winking, 0.9f);
}

}  // namespace
}  // namespace mimic
