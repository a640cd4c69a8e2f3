#include "sender/observe/observation.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/sender/observe/synthetic_face.h"

namespace mimic {
namespace {

using namespace testing_face;
constexpr float kTolerance = 1e-4f;

TEST(ObservationTest, NeutralFaceReadsItsHandDrawnGeometry) {
  const ObserverSignals s = Measure(NeutralFace());
  EXPECT_NEAR(s.iod, 100.0f, kTolerance);
  EXPECT_NEAR(s.mouth_open, 2.0f / 44.0f, kTolerance);
  EXPECT_NEAR(s.mouth_width, 0.6f, kTolerance);
  EXPECT_NEAR(s.ear_r, 20.0f / 60.0f, kTolerance);
  EXPECT_NEAR(s.ear_l, 20.0f / 60.0f, kTolerance);
  // Brows: mean y 138.6 against the eye line at 170.
  EXPECT_NEAR(s.brow_r, (170 - 138.6f) / 100, kTolerance);
  EXPECT_NEAR(s.brow_l, (170 - 138.6f) / 100, kTolerance);
  EXPECT_NEAR(s.roll, 0.0f, kTolerance);
  EXPECT_NEAR(s.yaw, 0.0f, kTolerance);
  EXPECT_NEAR(s.pitch, 0.35f, kTolerance);
}

TEST(ObservationTest, OpeningTheMouthRaisesMouthOpenOnly) {
  const ObserverSignals a = Measure(NeutralFace());
  const ObserverSignals b = Measure(OpenMouth(NeutralFace(), 20));
  EXPECT_NEAR(b.mouth_open, 22.0f / 44.0f, kTolerance);
  EXPECT_NEAR(b.mouth_width, a.mouth_width, kTolerance);
  EXPECT_NEAR(b.ear_l, a.ear_l, kTolerance);
  EXPECT_NEAR(b.brow_l, a.brow_l, kTolerance);
}

TEST(ObservationTest, WideningTheMouthRaisesMouthWidth) {
  const ObserverSignals b = Measure(WidenMouth(NeutralFace(), 8));
  EXPECT_NEAR(b.mouth_width, 0.76f, kTolerance);
}

TEST(ObservationTest, ClosingTheSubjectsRightEyeLowersEarROnly) {
  const ObserverSignals half = Measure(CloseEye(NeutralFace(), 36, 0.5f));
  EXPECT_NEAR(half.ear_r, 10.0f / 60.0f, kTolerance);
  EXPECT_NEAR(half.ear_l, 20.0f / 60.0f, kTolerance);
  const ObserverSignals shut = Measure(CloseEye(NeutralFace(), 36, 1.0f));
  EXPECT_NEAR(shut.ear_r, 0.0f, kTolerance);
  // The subject's left eye is on the image's right, indices 42–47.
  const ObserverSignals left = Measure(CloseEye(NeutralFace(), 42, 1.0f));
  EXPECT_NEAR(left.ear_l, 0.0f, kTolerance);
  EXPECT_NEAR(left.ear_r, 20.0f / 60.0f, kTolerance);
}

TEST(ObservationTest, RaisingOneBrowRaisesThatSideOnly) {
  const ObserverSignals a = Measure(NeutralFace());
  const ObserverSignals b = Measure(RaiseBrow(NeutralFace(), 22, 10));
  EXPECT_NEAR(b.brow_l - a.brow_l, 0.1f, kTolerance);
  EXPECT_NEAR(b.brow_r, a.brow_r, kTolerance);
}

TEST(ObservationTest, ClockwiseTiltIsPositiveRollAndLeavesShapeSignalsAlone) {
  const float tilt = 0.3f;
  const Landmarks tilted = Transform(RaiseBrow(NeutralFace(), 17, 6), tilt);
  // Clockwise on screen with y down: the eye on the image's right is lower.
  ASSERT_GT(tilted.p[45].y(), tilted.p[36].y());
  const ObserverSignals upright = Measure(RaiseBrow(NeutralFace(), 17, 6));
  const ObserverSignals s = Measure(tilted);
  EXPECT_NEAR(s.roll, tilt, kTolerance);
  EXPECT_NEAR(s.brow_r, upright.brow_r, kTolerance);
  EXPECT_NEAR(s.brow_l, upright.brow_l, kTolerance);
  EXPECT_NEAR(s.mouth_open, upright.mouth_open, kTolerance);
  EXPECT_NEAR(s.ear_r, upright.ear_r, kTolerance);
  EXPECT_NEAR(s.pitch, upright.pitch, kTolerance);
  EXPECT_NEAR(Measure(Transform(NeutralFace(), -tilt)).roll, -tilt, kTolerance);
}

TEST(ObservationTest, SignalsDoNotDependOnFaceSize) {
  const Landmarks face = OpenMouth(CloseEye(NeutralFace(), 42, 0.4f), 12);
  const ObserverSignals a = Measure(face);
  const ObserverSignals b = Measure(Transform(face, 0, 0.5f));
  EXPECT_NEAR(b.iod, 50.0f, kTolerance);
  EXPECT_NEAR(b.mouth_open, a.mouth_open, kTolerance);
  EXPECT_NEAR(b.mouth_width, a.mouth_width, kTolerance);
  EXPECT_NEAR(b.ear_l, a.ear_l, kTolerance);
  EXPECT_NEAR(b.brow_r, a.brow_r, kTolerance);
  EXPECT_NEAR(b.yaw, a.yaw, kTolerance);
}

TEST(ObservationTest, NoseTowardImageRightIsPositiveYawAlongATiltedEyeLine) {
  // Turning to their own left moves the subject's nose toward the image's
  // right (unmirrored camera): the motor vector's +ve head_yaw.
  EXPECT_NEAR(Measure(ShiftNose(NeutralFace(), 10, 0)).yaw, 0.1f, kTolerance);
  EXPECT_NEAR(Measure(ShiftNose(NeutralFace(), -10, 0)).yaw, -0.1f, kTolerance);
  // Measured along the eye line, so a tilt alone is no turn.
  const ObserverSignals t = Measure(Transform(ShiftNose(NeutralFace(), 10, 0), 0.4f));
  EXPECT_NEAR(t.yaw, 0.1f, kTolerance);
  EXPECT_NEAR(t.pitch, 0.35f, kTolerance);
}

TEST(ObservationTest, NoseFurtherBelowTheEyesIsLargerPitch) {
  EXPECT_NEAR(Measure(ShiftNose(NeutralFace(), 0, 8)).pitch, 0.43f, kTolerance);
}

TEST(ObservationTest, DegeneratePointsAreNotMeasuredRatherThanInfinite) {
  Landmarks l = NeutralFace();
  l.p[45] = l.p[36];
  l.p[64] = l.p[60];
  const ObserverSignals s = Measure(l);
  EXPECT_TRUE(std::isnan(s.mouth_open));
  EXPECT_TRUE(std::isnan(s.mouth_width));
  EXPECT_TRUE(std::isnan(s.roll));
  EXPECT_TRUE(std::isnan(s.yaw));
  EXPECT_FALSE(std::isnan(s.ear_r));
}

}  // namespace
}  // namespace mimic
