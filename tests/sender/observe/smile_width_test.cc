#include "sender/observe/smile_width.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace mimic {
namespace {

// A calibration that talks and smiles: the narrowest usual width is the
// rest, not the median, and a widening lifts the level in the far face's
// units.
TEST(SmileWidthTest, TheNarrowestUsualWidthIsTheRestAndAWideningSmiles) {
  std::vector<float> width;
  for (int i = 0; i < 200; ++i) {
    // At rest 0.55 a fifth of the time, talking at 0.57-0.60, smiling at 0.66.
    const float w = i % 5 == 0 ? 0.55f : i % 5 == 4 ? 0.66f : 0.57f + 0.01f * static_cast<float>(i % 4);
    width.push_back(w);
  }
  width.push_back(std::nanf(""));
  const SmileWidth s = SmileWidth::FromCalibration(width);
  ASSERT_TRUE(s.valid());
  EXPECT_FLOAT_EQ(s.rest(), 0.55f);
  EXPECT_FLOAT_EQ(s.Level(0.55f), 0.0f);
  EXPECT_NEAR(s.Level(0.55f + 0.5f * SmileWidth::kWidthPerZygomatic), 0.5f, 1e-4f);
  EXPECT_FLOAT_EQ(s.Level(0.50f), 0.0f) << "a narrowed mouth is no smile";
  EXPECT_FLOAT_EQ(s.Level(1.2f), 1.0f);
  EXPECT_FLOAT_EQ(s.Level(std::nanf("")), 0.0f);
}

TEST(SmileWidthTest, TooFewReadingsGiveNoLevel) {
  EXPECT_FALSE(SmileWidth::FromCalibration(std::vector<float>(SmileWidth::kMinFrames - 1, 0.55f)).valid());
  EXPECT_TRUE(SmileWidth::FromCalibration(std::vector<float>(SmileWidth::kMinFrames, 0.55f)).valid());
  EXPECT_FALSE(SmileWidth().valid());
  EXPECT_FALSE(SmileWidth(std::nanf("")).valid());
  EXPECT_FALSE(SmileWidth(0.0f).valid());
}

}  // namespace
}  // namespace mimic
