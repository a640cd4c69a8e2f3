// UsualAperture: the blink point follows the person's usual eye aspect
// through the call, seeded by the calibration's.
#include "sender/observe/usual_aperture.h"

#include <cmath>

#include <gtest/gtest.h>

namespace mimic {
namespace {

// open 0.35, median 0.30 on both eyes.
EyeAperture Start() { return EyeAperture({0.35f, 0.21f, 0.09f}, {0.35f, 0.21f, 0.09f}); }

TEST(UsualApertureTest, StartsAtTheCalibrationsScale) {
  const UsualAperture u(Start());
  EXPECT_FLOAT_EQ(u.aperture().left().half, 0.21f);
  EXPECT_NEAR(u.Median(0), 0.30f, UsualAperture::kBinWidth);
}

TEST(UsualApertureTest, TheBlinkPointMovesToTheUsualApertureOfTheCall) {
  UsualAperture u(Start());
  // The call's usual aspect is 0.32, wider than the calibration's 0.30:
  // after more frames than the seed's weight, the median is the call's.
  for (int i = 0; i < 3 * UsualAperture::kSeedFrames; ++i) u.Add(0.32f, 0.32f);
  EXPECT_NEAR(u.Median(0), 0.32f, UsualAperture::kBinWidth);
  EXPECT_NEAR(u.aperture().left().half, 0.7f * 0.32f, 0.7f * UsualAperture::kBinWidth);
  EXPECT_NEAR(u.aperture().right().shut, 0.3f * 0.32f, 0.3f * UsualAperture::kBinWidth);
  EXPECT_FLOAT_EQ(u.aperture().left().open, 0.35f);  // the open end stays
}

TEST(UsualApertureTest, ItChangesOnlyEveryRefreshAndSkipsMissingReadings) {
  UsualAperture u(Start());
  for (int i = 0; i < 2 * UsualAperture::kSeedFrames; ++i) {
    u.Add(std::nanf(""), -1.f);  // no reading: not counted
  }
  EXPECT_NEAR(u.Median(0), 0.30f, UsualAperture::kBinWidth);
  for (int i = 0; i < UsualAperture::kRefreshFrames - 1; ++i) u.Add(0.25f, 0.25f);
  EXPECT_FLOAT_EQ(u.aperture().left().half, 0.21f);  // not refreshed yet
}

// Long closures (someone crying) do not make shut the norm: the median is
// held at or above 0.8 × open, as at calibration.
TEST(UsualApertureTest, AMostlyShutCallDoesNotMakeShutTheNorm) {
  UsualAperture u(Start());
  for (int i = 0; i < 10 * UsualAperture::kSeedFrames; ++i) u.Add(0.08f, 0.08f);
  EXPECT_NEAR(u.aperture().left().half, 0.7f * 0.8f * 0.35f, 1e-5);
  EXPECT_GT(u.aperture().LidLeft(0.08f), 0.75f);
  EXPECT_LT(u.aperture().LidLeft(0.33f), 0.1f);
}

TEST(UsualApertureTest, WithoutAValidStartNothingIsLearned) {
  UsualAperture u{EyeAperture()};
  for (int i = 0; i < 2 * UsualAperture::kSeedFrames; ++i) u.Add(0.3f, 0.3f);
  EXPECT_FALSE(u.aperture().valid());
}

}  // namespace
}  // namespace mimic
