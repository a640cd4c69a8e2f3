// The clips of the face-model closed-loop check (see
// actor_closed_loop_test.cc): a model-driven calibration session of the
// face presets, and a different test performance with head motion ±15 px,
// scale ±10 %, lighting gain ±20 % and noise σ = 4.
#pragma once

#include <cmath>

#include "common/face/expressions.h"
#include "sender/calib/session.h"
#include "sender/capture/synthetic_actor_source.h"
#include "tests/sender/calib/closed_loop.h"
#include "tests/sender/track/synthetic_actor.h"

namespace mimic::testing {


inline constexpr double kFps = 30.0;

inline MotorVector Preset(const char* name, float amount = 1) {
  MotorVector y = *FindExpression(name);
  y.head(kNumMuscles) *= amount;
  return y;
}

inline MotorVector Blink() {
  MotorVector y = NeutralMotorVector();
  y[kUpperEyelidL] = y[kUpperEyelidR] = 1;
  return y;
}

// A quarter-strength surprise hold as well as the half: a view's
// correlation falls off roughly quadratically with the brows' travel, so
// the linear-ramp interpolation between neutral and half-raised brows
// alone underestimates small raises.
inline ModelDrivenSession Session() {
  SessionOptions o;
  o.countdown_s = 0.5;
  o.hold_s = 1.0;
  o.settle_s = 0.2;
  return *ModelDrivenSession::Create(
      {{"neutral", Preset("neutral")}, {"smile_half", Preset("smile", 0.5f)},
       {"smile", Preset("smile")}, {"surprise_quarter", Preset("surprise", 0.25f)},
       {"surprise_half", Preset("surprise", 0.5f)},
       {"surprise", Preset("surprise")}, {"jaw_half", Preset("jaw_open", 0.5f)},
       {"jaw_open", Preset("jaw_open")}, {"blink", Blink()}, {"neutral_again", Preset("neutral")}},
      o);
}

inline ActorFrame CalibrationFrame(const ModelDrivenSession& s, int64_t i) {
  const auto step = s.At(i / kFps);
  const int n = static_cast<int>(s.targets().size());
  const int k = step.target < 0 ? n - 1 : step.target;
  const MotorVector& to = s.targets()[k].y;
  const MotorVector& from = s.targets()[k > 0 ? k - 1 : 0].y;
  float a = 1;
  if (step.phase == ModelDrivenSession::Phase::kCountdown) {
    a = SmoothStep(static_cast<float>(1 - step.remaining_s / s.options().countdown_s));
  }
  ActorFrame f;
  f.y = from + a * (to - from);
  f.noise_sigma = 4;  // the same camera as the test clip
  return f;
}

inline ActorFrame TestFrame(int64_t i) {
  const float t = static_cast<float>(i / kFps);
  constexpr float kPi = 3.14159265f;
  ActorFrame f;
  MotorVector y = NeutralMotorVector();
  struct Episode { float start, length; const char* preset; float peak; };
  constexpr Episode kMouth[] = {{0.3f, 1.6f, "smile", 0.8f},    {2.1f, 1.4f, "surprise", 0.7f},
                                {3.7f, 1.5f, "jaw_open", 0.9f}, {5.4f, 1.6f, "smile", 0.4f},
                                {7.2f, 1.5f, "surprise", 1.0f}, {8.9f, 1.4f, "jaw_open", 0.5f},
                                {10.4f, 1.4f, "smile", 1.0f}};
  for (const auto& e : kMouth) {
    const float u = (t - e.start) / e.length;
    if (u < 0 || u > 1) continue;
    const float env = SmoothStep(u / 0.3f) * SmoothStep((1 - u) / 0.3f);
    y.head(kNumMuscles) += e.peak * env * FindExpression(e.preset)->head(kNumMuscles);
  }
  struct BlinkEp { float start, left, right; };
  constexpr BlinkEp kBlinks[] = {{1.0f, 1, 1}, {2.6f, 1, 0}, {4.4f, 1, 1}, {6.1f, 0, 1},
                                 {7.6f, 0.6f, 0.6f}, {9.3f, 1, 1}, {11.0f, 0, 1}};
  for (const auto& b : kBlinks) {
    const float u = (t - b.start) / 0.4f;
    if (u < 0 || u > 1) continue;
    const float env = SmoothStep(u / 0.35f) * SmoothStep((1 - u) / 0.35f);
    y[kUpperEyelidL] += b.left * env;
    y[kUpperEyelidR] += b.right * env;
  }
  y[kHeadTx] = 15.0f / 320 * std::sin(2 * kPi * t / 4.3f);
  y[kHeadTy] = 15.0f / 240 * std::sin(2 * kPi * t / 3.1f + 1.0f);
  y[kHeadScale] = 1.0f + 0.10f * std::sin(2 * kPi * t / 5.7f + 0.5f);
  f.y = ClampToRange(y);
  f.gain = 1.0f + 0.20f * std::sin(2 * kPi * t / 2.9f);
  f.noise_sigma = 4;
  return f;
}

// Calibrates on the session clip with `options` (ROI set here), then runs
// the 360-frame test clip. Needs a display (GL).
inline StatusOr<LoopStats> RunActorClosedLoop(CalibratorOptions options) {
  const ModelDrivenSession session = Session();
  auto calib = MakeSyntheticActor([&](int64_t i) { return CalibrationFrame(session, i); },
                                  static_cast<int64_t>(session.duration_s() * kFps), 11);
  if (!calib) return Unavailable("cannot open the synthetic actor (no display?)");
  MIMIC_ASSIGN_OR_RETURN(Frame first, calib->Render(CalibrationFrame(session, 0)));
  options.tracker.roi = RoiAround(first.truth->pose.tx, first.truth->pose.ty);
  MIMIC_ASSIGN_OR_RETURN(CalibrationRun run, CalibrateModelDriven(*calib, session, options));
  auto test = MakeSyntheticActor(TestFrame, 360, 99);
  if (!test) return Unavailable("cannot open the synthetic actor (no display?)");
  return RunClosedLoop(*test, run.calibrator->tracker(), run.result.mapper);
}

}  // namespace mimic::testing
