// FaceLossEasing: a face that goes missing for a frame or two is held; one
// that stays lost eases the far face to neutral over half a second; a face
// that comes back is followed at once.
#include "sender/map/face_loss_easing.h"

#include <gtest/gtest.h>

namespace mimic {
namespace {

constexpr Micros kFrameUs = 50'000;  // 20 fps: the ease's halfway point falls on a frame
constexpr float kTolerance = 1e-5f;

MotorVector Expression() {
  MotorVector y = NeutralMotorVector();
  y[kJawOpen] = 0.8f;
  y[kUpperEyelidL] = 0.6f;
  y[kZygomaticMajorR] = 0.4f;
  return y;
}

float DistanceToNeutral(const MotorVector& y) { return (y - NeutralMotorVector()).norm(); }

TEST(FaceLossEasingTest, FramesWithAFacePassThrough) {
  FaceLossEasing easing;
  EXPECT_LT((easing.Next(Expression(), 0) - Expression()).norm(), kTolerance);
  EXPECT_FALSE(easing.lost());
}

TEST(FaceLossEasingTest, AFewMissedFramesHoldTheLastExpression) {
  FaceLossEasingOptions o;
  o.hold_frames = 5;
  FaceLossEasing easing(o);
  Micros t = 0;
  easing.Next(Expression(), t);
  for (int i = 1; i < o.hold_frames; ++i) {
    t += kFrameUs;
    EXPECT_LT((easing.Next(std::nullopt, t) - Expression()).norm(), kTolerance) << "miss " << i;
    EXPECT_FALSE(easing.lost());
  }
}

TEST(FaceLossEasingTest, ALostFaceEasesToNeutralOverHalfASecond) {
  FaceLossEasingOptions o;
  o.hold_frames = 5;
  o.ease_us = 500'000;
  FaceLossEasing easing(o);
  Micros t = 0;
  easing.Next(Expression(), t);
  for (int i = 1; i < o.hold_frames; ++i) easing.Next(std::nullopt, t += kFrameUs);
  // The hold_frames-th miss is the loss; easing starts from the held face.
  const Micros lost_at = t += kFrameUs;
  MotorVector y = easing.Next(std::nullopt, lost_at);
  EXPECT_TRUE(easing.lost());
  EXPECT_NEAR(DistanceToNeutral(y), DistanceToNeutral(Expression()), kTolerance);
  float previous = DistanceToNeutral(y);
  while (t - lost_at < o.ease_us) {
    y = easing.Next(std::nullopt, t += kFrameUs);
    const float d = DistanceToNeutral(y);
    if (t - lost_at < o.ease_us) {
      EXPECT_LT(d, previous) << "at " << (t - lost_at) << " us";
    }
    previous = d;
    if (t - lost_at == o.ease_us / 2) {
      EXPECT_NEAR(d, 0.5f * DistanceToNeutral(Expression()), 1e-4f) << "halfway";
    }
  }
  EXPECT_LT(DistanceToNeutral(y), kTolerance) << "neutral after ease_us";
  EXPECT_LT(DistanceToNeutral(easing.Next(std::nullopt, t + 10 * kFrameUs)), kTolerance);
}

TEST(FaceLossEasingTest, AFaceThatComesBackIsFollowedAtOnce) {
  FaceLossEasing easing;
  Micros t = 0;
  easing.Next(Expression(), t);
  for (int i = 0; i < 20; ++i) easing.Next(std::nullopt, t += kFrameUs);
  ASSERT_TRUE(easing.lost());
  MotorVector back = NeutralMotorVector();
  back[kJawOpen] = 0.3f;
  EXPECT_LT((easing.Next(back, t += kFrameUs) - back).norm(), kTolerance);
  EXPECT_FALSE(easing.lost());
  // A second loss eases from the new expression, starting afresh.
  for (int i = 0; i < 5; ++i) easing.Next(std::nullopt, t += kFrameUs);
  EXPECT_TRUE(easing.lost());
  const MotorVector y = easing.Next(std::nullopt, t += kFrameUs);
  EXPECT_GT(y[kJawOpen], 0.2f) << "the second loss must not start already eased";
}

}  // namespace
}  // namespace mimic
