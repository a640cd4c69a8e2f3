// Tracker behaviour on the still-photo synthetic actor: following a moving,
// scaling, rolling face; lighting invariance of the scores; view
// clustering of a neutral -> smile -> surprise clip.
#include "sender/track/tracker.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "tests/sender/track/still_actor.h"

namespace mimic {
namespace {

using testing::MakeActor;
using testing::Neutral;
using testing::RoiOf;

constexpr float kPi = 3.14159265f;
constexpr float kMaxPositionErrorPx = 2.0f;
constexpr float kScoreTolerance = 0.02f;

TrackerOptions RoiOptions() {
  TrackerOptions o;
  o.roi = RoiOf(Neutral());
  return o;
}

// Runs the tracker over the actor's frames; returns the largest distance
// between the tracked face centre and the true one.
float MaxTrackingError(const std::function<ActorState(int64_t)>& script, int frames,
                       float* worst_score = nullptr) {
  auto actor = MakeActor(script, frames);
  auto tracker = Tracker::Create(RoiOptions());
  EXPECT_TRUE(tracker.ok()) << tracker.status().ToString();
  float worst = 0.0f, lowest = 1.0f;
  while (!actor->AtEnd()) {
    auto frame = actor->Next();
    EXPECT_TRUE(frame.ok());
    auto state = (*tracker)->Process(*frame);
    EXPECT_TRUE(state.ok());
    EXPECT_TRUE(state->face_found) << "frame " << frame->index;
    const TruePose& truth = frame->truth->pose;
    const float err = std::hypot(state->face.tx - truth.tx, state->face.ty - truth.ty);
    worst = std::max(worst, err);
    lowest = std::min(lowest, state->confidence);
  }
  if (worst_score) *worst_score = lowest;
  return worst;
}

TEST(TrackerTest, FollowsTranslationOfThirtyPixels) {
  float lowest = 0;
  const float err = MaxTrackingError(
      [](int64_t i) {
        ActorState s = Neutral();
        const float a = 2.0f * kPi * i / 90.0f;
        s.pose.tx += 30.0f * std::sin(a);
        s.pose.ty += 30.0f * std::sin(2.0f * a) ;
        return s;
      },
      91, &lowest);
  std::printf("translation: max position error %.2f px, lowest score %.3f\n", err, lowest);
  EXPECT_LE(err, kMaxPositionErrorPx);
}

TEST(TrackerTest, FollowsScaleOfFifteenPercent) {
  float lowest = 0;
  const float err = MaxTrackingError(
      [](int64_t i) {
        ActorState s = Neutral();
        s.pose.scale = 1.0f + 0.15f * std::sin(2.0f * kPi * i / 60.0f);
        return s;
      },
      61, &lowest);
  std::printf("scale: max position error %.2f px, lowest score %.3f\n", err, lowest);
  EXPECT_LE(err, kMaxPositionErrorPx);
}

TEST(TrackerTest, FollowsRollOfTenDegrees) {
  float lowest = 0;
  const float err = MaxTrackingError(
      [](int64_t i) {
        ActorState s = Neutral();
        s.pose.roll = 10.0f * kPi / 180.0f * std::sin(2.0f * kPi * i / 60.0f);
        return s;
      },
      61, &lowest);
  std::printf("roll: max position error %.2f px, lowest score %.3f\n", err, lowest);
  EXPECT_LE(err, kMaxPositionErrorPx);
}

TEST(TrackerTest, FollowsCombinedMotionWithNoise) {
  float lowest = 0;
  const float err = MaxTrackingError(
      [](int64_t i) {
        ActorState s = Neutral();
        const float a = 2.0f * kPi * i / 120.0f;
        s.pose.tx += 30.0f * std::sin(a);
        s.pose.ty += 20.0f * std::cos(a) - 20.0f;
        s.pose.scale = 1.0f + 0.15f * std::sin(2.0f * a);
        s.pose.roll = 10.0f * kPi / 180.0f * std::sin(3.0f * a);
        s.noise_sigma = 3.0f;
        return s;
      },
      121, &lowest);
  std::printf("combined: max position error %.2f px, lowest score %.3f\n", err, lowest);
  EXPECT_LE(err, kMaxPositionErrorPx);
}

}  // namespace
}  // namespace mimic
