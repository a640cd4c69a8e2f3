// The paper's wink case (§6): trained only on "both eyes open" and "both
// eyes closed", closing one eye. Decoupled, each eye's interpolator sees
// only its own eye: the closed lid follows (≥ 0.7) and the open one stays
// open (≤ 0.2). Fully coupled, one interpolator reads the whole face,
// which lies between its two examples: both lids part-close together — the
// failure the paper describes.
#include <cstdio>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "tests/sender/calib/closed_loop.h"
#include "tests/sender/calib/lid_actor.h"

namespace mimic {
namespace {

using testing::LidActor;
using testing::LidState;
using testing::SmoothStep;

constexpr double kFps = 30.0;
constexpr float kClosedLidMin = 0.7f;
constexpr float kOpenLidMax = 0.2f;

MotorVector Lids(float l, float r) {
  MotorVector y = NeutralMotorVector();
  y[kUpperEyelidL] = l;
  y[kUpperEyelidR] = r;
  return y;
}

ModelDrivenSession Session() {
  SessionOptions o;
  o.countdown_s = 0.4;
  o.hold_s = 0.8;
  o.settle_s = 0.2;
  return *ModelDrivenSession::Create(
      {{"open", Lids(0, 0)}, {"closed", Lids(1, 1)}, {"open", Lids(0, 0)}, {"closed", Lids(1, 1)}},
      o);
}

LidState CalibrationScript(const ModelDrivenSession& session, int64_t i) {
  LidState s;
  s.actor = testing::Neutral();
  const auto step = session.At(i / kFps);
  const int k = step.target < 0 ? 3 : step.target;
  const float to = session.targets()[k].y[kUpperEyelidL];
  const float from = k > 0 ? session.targets()[k - 1].y[kUpperEyelidL] : 0.0f;
  float a = 1;
  if (step.phase == ModelDrivenSession::Phase::kCountdown) {
    a = SmoothStep(static_cast<float>(1 - step.remaining_s / session.options().countdown_s));
  }
  s.blink_left = s.blink_right = from + a * (to - from);
  return s;
}

struct WinkResult {
  float winking_lid = 0, open_lid = 0;  // mean estimates over the held wink
};

// Calibrates with `coupling`, then holds a wink of the subject's left eye
// (frames 10..40 closed) and one of the right eye (frames 60..90), with a
// little head motion and noise. Returns the mean estimated lids over both
// held winks (winking side vs the other).
WinkResult RunWink(Coupling coupling) {
  const ModelDrivenSession session = Session();
  auto calib = LidActor::Make([&](int64_t i) { return CalibrationScript(session, i); },
                              static_cast<int64_t>(session.duration_s() * kFps), 5);
  if (!calib) return {};
  CalibratorOptions o;
  o.tracker.roi = testing::RoiOf(testing::Neutral());
  o.coupling = coupling;
  auto run = testing::CalibrateModelDriven(*calib, session, o);
  EXPECT_TRUE(run.ok()) << run.status().ToString();
  if (!run.ok()) return {};
  auto script = [](int64_t i) {
    LidState s;
    s.actor = testing::Neutral();
    s.actor.pose.tx += 4.0f * std::sin(i * 0.1f);
    s.actor.noise_sigma = 2.0f;
    if (i >= 10 && i < 40) s.blink_left = 1;
    if (i >= 60 && i < 90) s.blink_right = 1;
    return s;
  };
  auto test = LidActor::Make(script, 100, 6);
  if (!test) return {};
  Tracker& tracker = run->calibrator->tracker();
  tracker.set_learning(false);
  WinkResult w;
  int n = 0;
  for (int64_t i = 0; i < 100; ++i) {
    auto frame = test->Next();
    EXPECT_TRUE(frame.ok());
    // MIMIC_WINK_PNG=DIR writes the held winks' first frames, to look at.
    if (const char* dir = std::getenv("MIMIC_WINK_PNG"); dir && (i == 5 || i == 20 || i == 70)) {
      cv::imwrite(std::string(dir) + "/wink_" + std::to_string(i) + ".png", frame->grey);
    }
    auto state = tracker.Process(*frame);
    EXPECT_TRUE(state.ok() && state->face_found) << "frame " << i;
    MotorVector y;
    EXPECT_TRUE(run->result.mapper.Map(*state, &y).ok());
    const bool left_hold = i >= 15 && i < 40, right_hold = i >= 65 && i < 90;
    if (!left_hold && !right_hold) continue;
    w.winking_lid += left_hold ? y[kUpperEyelidL] : y[kUpperEyelidR];
    w.open_lid += left_hold ? y[kUpperEyelidR] : y[kUpperEyelidL];
    ++n;
  }
  w.winking_lid /= n;
  w.open_lid /= n;
  std::printf("%s: winking lid %.3f, other lid %.3f (views: face %d, eyes %d/%d)\n",
              CouplingName(coupling), w.winking_lid, w.open_lid, run->result.views[0],
              run->result.views[1], run->result.views[2]);
  return w;
}

TEST(WinkTest, DecoupledEyesLetOneEyeClose) {
  const WinkResult w = RunWink(Coupling::kDecoupled);
  EXPECT_GE(w.winking_lid, kClosedLidMin);
  EXPECT_LE(w.open_lid, kOpenLidMax);
}

TEST(WinkTest, FullCouplingHalfClosesBothEyes) {
  const WinkResult w = RunWink(Coupling::kFullFace);
  // The open eye's lid closes along with the winking one: the two lids
  // cannot be told apart, and both end up part-way closed (the paper saw
  // "half-closing both eyes").
  EXPECT_GT(w.open_lid, kOpenLidMax);
  EXPECT_NEAR(w.winking_lid, w.open_lid, 0.1f);
  EXPECT_LT(w.winking_lid, 0.9f);
  EXPECT_LT(w.open_lid, 0.9f);
}

}  // namespace
}  // namespace mimic
