// The two clips of the closed-loop accuracy check, on the lid-and-jaw
// still actor (lid_actor.h):
//   - calibration: a model-driven session of target expressions; during
//     each countdown the actor eases into the next target, then holds it,
//     swaying by a pixel or two, seen by the same camera (σ = 4 noise);
//   - test: a different performance — other intensities, smooth onsets,
//     blinks and winks over mouth expressions — with the head moving
//     ±15 px, scaling ±10 %, lighting gain ±20 % and σ = 4 grey levels of
//     sensor noise.
#pragma once

#include <cmath>
#include <memory>
#include <vector>

#include "sender/calib/session.h"
#include "tests/sender/calib/closed_loop.h"
#include "tests/sender/calib/lid_actor.h"

namespace mimic::testing {

inline constexpr double kClipFps = 30.0;
inline constexpr int64_t kTestClipFrames = 360;

struct ClipExpression {
  const char* name;
  float smile, surprise, jaw, blink_l, blink_r;
};

inline const std::vector<ClipExpression>& CalibrationExpressions() {
  static const std::vector<ClipExpression> kList = {
      {"neutral", 0, 0, 0, 0, 0},      {"smile_half", 0.5f, 0, 0, 0, 0},
      {"smile", 1, 0, 0, 0, 0},        {"surprise_half", 0, 0.5f, 0, 0, 0},
      {"surprise", 0, 1, 0, 0, 0},     {"jaw_half", 0, 0, 0.5f, 0, 0},
      {"jaw_open", 0, 0, 1, 0, 0},     {"blink", 0, 0, 0, 1, 1},
      {"neutral_again", 0, 0, 0, 0, 0},
  };
  return kList;
}

inline MotorVector TruthOf(const ClipExpression& e) {
  MotorVector y = NeutralMotorVector();
  y[kZygomaticMajorL] = y[kZygomaticMajorR] = e.smile;
  y[kFrontalisInnerL] = y[kFrontalisInnerR] = e.surprise;
  y[kJawOpen] = e.jaw;
  y[kUpperEyelidL] = e.blink_l;
  y[kUpperEyelidR] = e.blink_r;
  return y;
}

inline ModelDrivenSession CalibrationSession() {
  std::vector<CalibrationTarget> targets;
  for (const auto& e : CalibrationExpressions()) targets.push_back({e.name, TruthOf(e)});
  SessionOptions o;
  o.countdown_s = 0.5;
  o.hold_s = 1.0;
  o.settle_s = 0.2;
  return *ModelDrivenSession::Create(std::move(targets), o);
}

inline LidState Apply(const ClipExpression& e, LidState s) {
  s.actor.smile = e.smile;
  s.actor.surprise = e.surprise;
  s.jaw = e.jaw;
  s.blink_left = e.blink_l;
  s.blink_right = e.blink_r;
  return s;
}

inline LidState LidCalibrationFrame(const ModelDrivenSession& session, int64_t i) {
  const auto& list = CalibrationExpressions();
  const auto step = session.At(i / kClipFps);
  const int k = step.target < 0 ? static_cast<int>(list.size()) - 1 : step.target;
  const ClipExpression& to = list[k];
  const ClipExpression& from = list[k > 0 ? k - 1 : 0];
  float a = 1;
  if (step.phase == ModelDrivenSession::Phase::kCountdown) {
    a = SmoothStep(static_cast<float>(1 - step.remaining_s / session.options().countdown_s));
  }
  auto mix = [&](float f, float t) { return f + a * (t - f); };
  const ClipExpression e{"", mix(from.smile, to.smile), mix(from.surprise, to.surprise),
                     mix(from.jaw, to.jaw), mix(from.blink_l, to.blink_l),
                     mix(from.blink_r, to.blink_r)};
  LidState s;
  s.actor = Neutral();
  // Same camera as the test clip (sensor noise), the user nearly still.
  s.actor.noise_sigma = 4.0f;
  s.actor.pose.tx += 2.0f * std::sin(i * 0.05f);
  s.actor.pose.ty += 1.5f * std::sin(i * 0.037f + 0.4f);
  return Apply(e, s);
}

inline LidState LidTestFrame(int64_t i) {
  LidState s;
  s.actor = Neutral();
  const float t = static_cast<float>(i / kClipFps);
  constexpr float kPi = 3.14159265f;
  s.actor.pose.tx += 15.0f * std::sin(2 * kPi * t / 4.3f);
  s.actor.pose.ty += 15.0f * std::sin(2 * kPi * t / 3.1f + 1.0f);
  s.actor.pose.scale = 1.0f + 0.10f * std::sin(2 * kPi * t / 5.7f + 0.5f);
  s.actor.gain = 1.0f + 0.20f * std::sin(2 * kPi * t / 2.9f);
  s.actor.noise_sigma = 4.0f;
  // Mouth and brow episodes, one at a time: (start s, length s, peaks).
  struct Episode { float start, length, smile, surprise, jaw; };
  constexpr Episode kMouth[] = {
      {0.3f, 1.6f, 0.8f, 0, 0}, {2.1f, 1.4f, 0, 0.7f, 0}, {3.7f, 1.5f, 0, 0, 0.9f},
      {5.4f, 1.6f, 0.4f, 0, 0}, {7.2f, 1.5f, 0, 1.0f, 0}, {8.9f, 1.4f, 0, 0, 0.5f},
      {10.4f, 1.4f, 1.0f, 0, 0}};
  for (const auto& e : kMouth) {
    const float u = (t - e.start) / e.length;
    if (u < 0 || u > 1) continue;
    const float env = SmoothStep(u / 0.3f) * SmoothStep((1 - u) / 0.3f);
    s.actor.smile += e.smile * env;
    s.actor.surprise += e.surprise * env;
    s.jaw += e.jaw * env;
  }
  // Blinks (both eyes) and winks, 0.4 s each, over whatever the mouth does.
  struct Blink { float start; float left, right; };
  constexpr Blink kBlinks[] = {{1.0f, 1, 1}, {2.6f, 1, 0}, {4.4f, 1, 1}, {6.1f, 0, 1},
                               {7.6f, 0.6f, 0.6f}, {9.3f, 1, 1}, {11.0f, 0, 1}};
  for (const auto& b : kBlinks) {
    const float u = (t - b.start) / 0.4f;
    if (u < 0 || u > 1) continue;
    const float env = SmoothStep(u / 0.35f) * SmoothStep((1 - u) / 0.35f);
    s.blink_left += b.left * env;
    s.blink_right += b.right * env;
  }
  return s;
}

struct ClosedLoopResult {
  CalibrationRun calibration;
  LoopStats stats;
};

// Calibrates on the calibration clip with `options`, then runs the test
// clip through the calibrated tracker and mapper.
inline StatusOr<ClosedLoopResult> RunClosedLoopClips(const CalibratorOptions& options) {
  const ModelDrivenSession session = CalibrationSession();
  auto calib = LidActor::Make([&](int64_t i) { return LidCalibrationFrame(session, i); },
                              static_cast<int64_t>(session.duration_s() * kClipFps), 11);
  if (!calib) return Internal("cannot make the calibration actor");
  ClosedLoopResult r;
  MIMIC_ASSIGN_OR_RETURN(r.calibration, CalibrateModelDriven(*calib, session, options));
  auto test = LidActor::Make(LidTestFrame, kTestClipFrames, 99);
  if (!test) return Internal("cannot make the test actor");
  MIMIC_ASSIGN_OR_RETURN(r.stats, RunClosedLoop(*test, r.calibration.calibrator->tracker(),
                                                r.calibration.result.mapper));
  return r;
}

}  // namespace mimic::testing
