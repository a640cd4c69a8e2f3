#include "sender/observe/brow_level.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace mimic {
namespace {

TEST(BrowLevelTest, TheUsualBrowIsTheRestAndARaiseLiftsTheLevel) {
  std::vector<float> left, right;
  for (int i = 0; i < 100; ++i) {
    // Mostly at rest (0.24 / 0.25 with jitter), raised 0.05 a fifth of the time.
    const float raise = i % 5 == 0 ? 0.05f : 0.0f;
    left.push_back(0.24f + raise + 0.002f * static_cast<float>(i % 3 - 1));
    right.push_back(0.25f + raise);
  }
  const BrowLevel b = BrowLevel::FromCalibration(left, right);
  ASSERT_TRUE(b.valid());
  EXPECT_NEAR(b.rest_left(), 0.24f, 0.0025f);
  EXPECT_FLOAT_EQ(b.rest_right(), 0.25f);
  EXPECT_FLOAT_EQ(b.Right(0.25f), 0.0f);
  EXPECT_NEAR(b.Right(0.25f + 0.05f), 0.05f / BrowLevel::kRaisePerFrontalis, 1e-4f);
  EXPECT_FLOAT_EQ(b.Right(0.2f), 0.0f) << "a lowered brow is no raise";
  EXPECT_FLOAT_EQ(b.Right(1.0f), 1.0f);
  EXPECT_FLOAT_EQ(b.Left(std::nanf("")), 0.0f);
}

TEST(BrowLevelTest, TooFewReadingsOnASideGiveNoLevel) {
  const std::vector<float> enough(BrowLevel::kMinFrames, 0.25f);
  const std::vector<float> few(BrowLevel::kMinFrames - 1, 0.25f);
  EXPECT_FALSE(BrowLevel::FromCalibration(enough, few).valid());
  EXPECT_TRUE(BrowLevel::FromCalibration(enough, enough).valid());
  EXPECT_FALSE(BrowLevel().valid());
  EXPECT_FALSE(BrowLevel(std::nanf(""), 0.25f).valid());
}

}  // namespace
}  // namespace mimic
