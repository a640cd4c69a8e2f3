#include "sender/observe/mouth_aperture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace mimic {
namespace {

// A talker: lips together (reading 0.02 with dlib's jitter) two thirds of
// the time, open 0.1-0.5 the rest.
std::vector<float> Talking() {
  std::vector<float> v;
  for (int i = 0; i < 300; ++i) {
    v.push_back(i % 3 == 2 ? 0.1f + 0.4f * static_cast<float>(i % 7) / 6.0f
                           : 0.02f + 0.005f * static_cast<float>(i % 5 - 2));
  }
  return v;
}

TEST(MouthApertureTest, ThePersonsClosedLipsAreTheRestAndTheOpeningAddsToTheJaw) {
  const MouthAperture m = MouthAperture::FromCalibration(Talking());
  ASSERT_TRUE(m.valid());
  EXPECT_NEAR(m.closed(), 0.015f, 0.006f);
  EXPECT_FLOAT_EQ(m.Jaw(m.closed()), 0.0f);
  EXPECT_NEAR(m.Jaw(m.closed() + 0.3f), 0.3f * MouthAperture::kJawPerOpening, 1e-5f);
  EXPECT_LT(m.Jaw(0.2f), m.Jaw(0.4f)) << "wider reads wider";
}

TEST(MouthApertureTest, TheJawStaysInItsRange) {
  const MouthAperture m(0.02f);
  EXPECT_FLOAT_EQ(m.Jaw(0.0f), 0.0f);
  EXPECT_FLOAT_EQ(m.Jaw(3.0f), 1.0f);
  EXPECT_FLOAT_EQ(m.Jaw(std::nanf("")), 0.0f);
}

// Someone who talked through the whole calibration does not make a half
// open mouth their rest.
TEST(MouthApertureTest, ACalibrationSpentWithTheMouthOpenCannotMakeOpenTheRest) {
  const MouthAperture m = MouthAperture::FromCalibration(std::vector<float>(100, 0.4f));
  ASSERT_TRUE(m.valid());
  EXPECT_FLOAT_EQ(m.closed(), MouthAperture::kMaxClosed);
  EXPECT_GT(m.Jaw(0.4f), 0.25f);
}

TEST(MouthApertureTest, TooFewReadingsGiveNoAperture) {
  std::vector<float> few(MouthAperture::kMinFrames - 1, 0.02f);
  few.push_back(std::nanf(""));
  EXPECT_FALSE(MouthAperture::FromCalibration(few).valid());
  EXPECT_FALSE(MouthAperture().valid());
}

}  // namespace
}  // namespace mimic
