// Closed loop on the still-photo synthetic actor (Grace Hopper's portrait,
// smile and surprise deformations with known amounts): calibrate
// model-driven from a scripted clip whose segments are known, then run a
// different clip with head motion, lighting changes and sensor noise
// through tracker + mapper and compare Y with the truth.
//
// The still actor renders only smile (zygomatic_major L/R) and surprise
// (frontalis_inner L/R); the face-model actor covers jaw and lids.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "tests/sender/calib/closed_loop.h"
#include "tests/sender/track/still_actor.h"

namespace mimic {
namespace {

using testing::CalibrateModelDriven;
using testing::RunClosedLoop;
using testing::SmoothStep;

constexpr double kFps = 30.0;
constexpr double kMaxRmse = 0.08;
constexpr double kMinCorrelation = 0.9;

struct Expression {
  const char* name;
  float smile, surprise;
};
constexpr Expression kTargets[] = {
    {"neutral", 0, 0}, {"smile_half", 0.5f, 0}, {"smile", 1, 0},
    {"surprise_half", 0, 0.5f}, {"surprise", 0, 1}, {"neutral_again", 0, 0},
};

MotorVector TruthOf(float smile, float surprise) {
  MotorVector y = NeutralMotorVector();
  y[kZygomaticMajorL] = y[kZygomaticMajorR] = smile;
  y[kFrontalisInnerL] = y[kFrontalisInnerR] = surprise;
  return y;
}

ModelDrivenSession MakeSession() {
  std::vector<CalibrationTarget> targets;
  for (const auto& e : kTargets) targets.push_back({e.name, TruthOf(e.smile, e.surprise)});
  SessionOptions o;
  o.countdown_s = 0.5;  // the actor moves into the next expression meanwhile
  o.hold_s = 1.0;
  o.settle_s = 0.2;
  return *ModelDrivenSession::Create(std::move(targets), o);
}

// The calibration clip: during each countdown the actor eases from the
// previous target to the next one and then holds it.
ActorState CalibrationScript(const ModelDrivenSession& session, int64_t i) {
  ActorState s = testing::Neutral();
  const double t = i / kFps;
  const auto step = session.At(t);
  const int k = step.target < 0 ? static_cast<int>(session.targets().size()) - 1 : step.target;
  const Expression& to = kTargets[k];
  const Expression& from = kTargets[k > 0 ? k - 1 : 0];
  float a = 1;
  if (step.phase == ModelDrivenSession::Phase::kCountdown) {
    a = SmoothStep(static_cast<float>(1 - step.remaining_s / session.options().countdown_s));
  }
  s.smile = from.smile + a * (to.smile - from.smile);
  s.surprise = from.surprise + a * (to.surprise - from.surprise);
  return s;
}

// The test clip: a different performance — expressions at other
// intensities, smooth onsets and offsets — with the head moving ±15 px,
// scaling ±10 %, lighting gain ±20 % and σ = 4 grey levels of noise.
ActorState TestScript(int64_t i) {
  ActorState s = testing::Neutral();
  const float t = static_cast<float>(i / kFps);
  constexpr float kPi = 3.14159265f;
  s.pose.tx += 15.0f * std::sin(2 * kPi * t / 4.3f);
  s.pose.ty += 15.0f * std::sin(2 * kPi * t / 3.1f + 1.0f);
  s.pose.scale = 1.0f + 0.10f * std::sin(2 * kPi * t / 5.7f + 0.5f);
  s.gain = 1.0f + 0.20f * std::sin(2 * kPi * t / 2.9f);
  s.noise_sigma = 4.0f;
  // Episodes: (start s, length s, smile peak, surprise peak).
  struct Episode { float start, length, smile, surprise; };
  constexpr Episode kEpisodes[] = {
      {0.3f, 1.6f, 0.8f, 0}, {2.2f, 1.4f, 0, 0.7f}, {3.9f, 1.8f, 0.35f, 0},
      {6.0f, 1.5f, 0, 1.0f}, {7.8f, 1.8f, 1.0f, 0}, {9.7f, 1.1f, 0, 0.4f}};
  for (const auto& e : kEpisodes) {
    const float u = (t - e.start) / e.length;
    if (u < 0 || u > 1) continue;
    const float env = SmoothStep(u / 0.3f) * SmoothStep((1 - u) / 0.3f);
    s.smile += e.smile * env;
    s.surprise += e.surprise * env;
  }
  return s;
}

CalibratorOptions Options(Coupling coupling) {
  CalibratorOptions o;
  o.tracker.roi = testing::RoiOf(testing::Neutral());
  o.coupling = coupling;
  return o;
}

TEST(StillClosedLoopTest, DecoupledCalibrationTracksSmileAndSurprise) {
  const ModelDrivenSession session = MakeSession();
  const int64_t calib_frames = static_cast<int64_t>(session.duration_s() * kFps);
  auto calib_actor = testing::MakeActor(
      [&](int64_t i) { return CalibrationScript(session, i); }, calib_frames, 11);
  ASSERT_NE(calib_actor, nullptr);
  auto run = CalibrateModelDriven(*calib_actor, session, Options(Coupling::kDecoupled));
  ASSERT_TRUE(run.ok()) << run.status().ToString();
  std::printf("views: face %d, eyes %d/%d, brows %d/%d, mouth %d\n", run->result.views[0],
              run->result.views[1], run->result.views[2], run->result.views[3],
              run->result.views[4], run->result.views[5]);

  auto test_actor = testing::MakeActor(TestScript, 330, 99);
  ASSERT_NE(test_actor, nullptr);
  auto stats = RunClosedLoop(*test_actor, run->calibrator->tracker(), run->result.mapper);
  ASSERT_TRUE(stats.ok()) << stats.status().ToString();
  testing::PrintStats("still actor, decoupled", *stats,
                      {kZygomaticMajorL, kZygomaticMajorR, kFrontalisInnerL, kFrontalisInnerR});
  EXPECT_EQ(stats->lost, 0);
  EXPECT_LE(stats->rmse, kMaxRmse);
  EXPECT_GE(stats->CorrelationOf(kZygomaticMajorL), kMinCorrelation);
  EXPECT_GE(stats->CorrelationOf(kFrontalisInnerL), kMinCorrelation);
}

}  // namespace
}  // namespace mimic
