// EyeAperture: a person's lids from their eye aspect ratios, scaled by
// what their calibration showed.
#include "sender/observe/eye_aperture.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace mimic {
namespace {

// Aspect ratios spread evenly over [lo, hi].
std::vector<float> Spread(float lo, float hi, int n = 101) {
  std::vector<float> v;
  for (int i = 0; i < n; ++i) v.push_back(lo + (hi - lo) * static_cast<float>(i) / (n - 1));
  return v;
}

TEST(EyeApertureTest, OpenHalfAndShutComeFromThePersonsOwnEyes) {
  const EyeAperture a = EyeAperture::FromCalibration(Spread(0.28f, 0.38f), Spread(0.24f, 0.30f));
  ASSERT_TRUE(a.valid());
  EXPECT_NEAR(a.left().open, 0.37f, 1e-3);  // 90th percentile
  EXPECT_NEAR(a.left().half, 0.7f * 0.33f, 1e-3);
  EXPECT_NEAR(a.left().shut, 0.3f * 0.33f, 1e-3);
  EXPECT_NEAR(a.right().open, 0.294f, 1e-3);
  EXPECT_NEAR(a.right().half, 0.7f * 0.27f, 1e-3);
  // The same aspect is a wider eye for the person whose eyes are narrower.
  EXPECT_GT(a.LidLeft(0.29f), a.LidRight(0.29f));
}

TEST(EyeApertureTest, TheLidRisesFromOpenThroughHalfToShutAndStaysInRange) {
  const EyeAperture a = EyeAperture::FromCalibration(Spread(0.28f, 0.38f), Spread(0.28f, 0.38f));
  ASSERT_TRUE(a.valid());
  const EyeRange& r = a.left();
  EXPECT_FLOAT_EQ(a.LidLeft(r.open), 0.0f);
  EXPECT_FLOAT_EQ(a.LidLeft(0.5f), 0.0f);  // wider than usual: still open
  EXPECT_NEAR(a.LidLeft(r.half), 0.5f, 1e-6);
  EXPECT_NEAR(a.LidLeft(r.shut), 1.0f, 1e-6);
  EXPECT_FLOAT_EQ(a.LidLeft(0.0f), 1.0f);
  float last = -1;
  for (float ear = 0.45f; ear >= 0.0f; ear -= 0.005f) {
    const float lid = a.LidLeft(ear);
    EXPECT_GE(lid, last) << ear;
    last = lid;
  }
  EXPECT_FLOAT_EQ(a.LidLeft(std::nanf("")), 0.0f);
}

// Someone who spent the calibration with the eyes mostly shut (crying):
// their open eye must still read open, not half shut.
TEST(EyeApertureTest, ACalibrationWithTheEyesShutDoesNotMakeShutTheNorm) {
  std::vector<float> mostly_shut = Spread(0.06f, 0.12f, 90);
  for (float x : Spread(0.27f, 0.30f, 10)) mostly_shut.push_back(x);
  const EyeAperture a = EyeAperture::FromCalibration(mostly_shut, mostly_shut);
  ASSERT_TRUE(a.valid());
  EXPECT_GE(a.left().open, EyeAperture::kMinOpen);
  EXPECT_LT(a.LidLeft(0.28f), 0.1f);
  EXPECT_GT(a.LidLeft(0.08f), 0.75f);  // their shut eye: mostly shut
}

TEST(EyeApertureTest, TooFewReadingsAreNotACalibration) {
  std::vector<float> few = Spread(0.28f, 0.38f, EyeAperture::kMinFrames - 1);
  std::vector<float> with_nans = Spread(0.28f, 0.38f, 40);
  for (int i = 0; i < 30; ++i) with_nans[i] = std::nanf("");
  EXPECT_FALSE(EyeAperture::FromCalibration(few, Spread(0.28f, 0.38f)).valid());
  EXPECT_FALSE(EyeAperture::FromCalibration(Spread(0.28f, 0.38f), with_nans).valid());
  EXPECT_FALSE(EyeAperture().valid());
}

TEST(FarEyeAspectAtPitchTest, OneFacingTheCameraNarrowerPitchedEitherWayHeldBeyondTheTable) {
  EXPECT_FLOAT_EQ(FarEyeAspectAtPitch(0.0f), 1.0f);
  EXPECT_FLOAT_EQ(FarEyeAspectAtPitch(std::nanf("")), 1.0f);
  float before = 1.0f;
  for (float p = 0.05f; p <= 0.41f; p += 0.05f) {
    const float down = FarEyeAspectAtPitch(p), up = FarEyeAspectAtPitch(-p);
    EXPECT_LT(down, before) << "chin down " << p;
    EXPECT_LT(up, 1.0f) << "chin up " << p;
    EXPECT_GT(up, 0.8f) << "chin up " << p;
    before = down;
  }
  EXPECT_NEAR(FarEyeAspectAtPitch(0.25f), (0.855f + 0.792f) / 2, 1e-5) << "linear between";
  EXPECT_FLOAT_EQ(FarEyeAspectAtPitch(0.7f), FarEyeAspectAtPitch(0.4f));
  EXPECT_FLOAT_EQ(FarEyeAspectAtPitch(-0.7f), FarEyeAspectAtPitch(-0.4f));
}

}  // namespace
}  // namespace mimic
