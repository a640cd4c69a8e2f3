// ImagePyramid built over part of a frame: the part it holds covers the
// region asked for at every level and equals the whole frame's pyramid
// there bit for bit, at inner edges and at the image's own edges alike.
#include "sender/track/pyramid.h"

#include <random>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

namespace mimic {
namespace {

cv::Mat NoiseImage(cv::Size size, uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat grey(size, CV_8UC1);
  rng.fill(grey, cv::RNG::UNIFORM, 0, 256);
  return grey;
}

// Whether `held` (level i of `part`) equals the same pixels of `whole`.
void ExpectPartEqualsWhole(const ImagePyramid& part, const ImagePyramid& whole, int i,
                           const std::string& where) {
  const cv::Mat& held = part.level(i);
  const cv::Point o = part.origin(i);
  ASSERT_GE(o.x, 0) << where;
  ASSERT_GE(o.y, 0) << where;
  ASSERT_LE(o.x + held.cols, whole.level(i).cols) << where;
  ASSERT_LE(o.y + held.rows, whole.level(i).rows) << where;
  const cv::Mat same = whole.level(i)(cv::Rect(o, held.size()));
  EXPECT_EQ(cv::norm(held, same, cv::NORM_INF), 0.0) << where;
}

TEST(ImagePyramidTest, PartEqualsTheWholeFramesPyramidAndCoversTheRegion) {
  std::mt19937 rng(7);
  for (const cv::Size size : {cv::Size(1280, 720), cv::Size(401, 299), cv::Size(640, 481)}) {
    const cv::Mat grey = NoiseImage(size, 1);
    for (int levels = 1; levels <= 6; ++levels) {
      ImagePyramid whole;
      whole.Build(grey, levels);
      ASSERT_TRUE(whole.whole());
      for (int trial = 0; trial < 40; ++trial) {
        // Regions inside, across the edges and larger than the image.
        std::uniform_int_distribution<int> x(-100, size.width), y(-100, size.height);
        std::uniform_int_distribution<int> w(1, size.width), h(1, size.height);
        const cv::Rect region(x(rng), y(rng), w(rng), h(rng));
        ImagePyramid part;
        part.Build(grey, levels, region);
        ASSERT_EQ(part.num_levels(), whole.num_levels());
        const cv::Rect in_image = region & cv::Rect(0, 0, size.width, size.height);
        for (int i = 0; i < part.num_levels(); ++i) {
          const std::string where = std::to_string(size.width) + "x" + std::to_string(size.height) +
                                    " levels " + std::to_string(levels) + " region " +
                                    std::to_string(region.x) + "," + std::to_string(region.y) +
                                    " " + std::to_string(region.width) + "x" +
                                    std::to_string(region.height) + " level " + std::to_string(i);
          EXPECT_EQ(part.image_size(i), whole.level(i).size()) << where;
          ExpectPartEqualsWhole(part, whole, i, where);
          if (in_image.empty()) continue;
          // Every level-i pixel the region touches is held.
          const cv::Point o = part.origin(i);
          const cv::Size held = part.level(i).size();
          EXPECT_LE(o.x, in_image.x >> i) << where;
          EXPECT_LE(o.y, in_image.y >> i) << where;
          EXPECT_GE(o.x + held.width, ((in_image.x + in_image.width - 1) >> i) + 1) << where;
          EXPECT_GE(o.y + held.height, ((in_image.y + in_image.height - 1) >> i) + 1) << where;
        }
      }
    }
  }
}

TEST(ImagePyramidTest, SmallRegionHoldsLessThanTheFrame) {
  const cv::Mat grey = NoiseImage({1280, 720}, 2);
  ImagePyramid part;
  part.Build(grey, 5, cv::Rect(600, 300, 100, 100));
  EXPECT_FALSE(part.whole());
  EXPECT_LT(part.level(0).total(), grey.total() / 10);
  EXPECT_EQ(part.image_size(0), grey.size());
}

TEST(ImagePyramidTest, LevelsBelowTheFirstHaveNoPixels) {
  const cv::Mat grey = NoiseImage({640, 480}, 3);
  ImagePyramid whole, part;
  whole.Build(grey, 4);
  part.Build(grey, 4, cv::Rect(0, 0, 640, 480), 2);
  EXPECT_FALSE(part.whole());
  EXPECT_TRUE(part.level(0).empty());
  EXPECT_TRUE(part.level(1).empty());
  for (int i = 2; i < 4; ++i) ExpectPartEqualsWhole(part, whole, i, "level " + std::to_string(i));
}

TEST(ImagePyramidTest, RegionCoveringTheImageBuildsTheWholeFrame) {
  const cv::Mat grey = NoiseImage({320, 240}, 4);
  ImagePyramid part;
  part.Build(grey, 3, cv::Rect(-10, -10, 400, 300));
  EXPECT_TRUE(part.whole());
  EXPECT_EQ(part.level(0).size(), grey.size());
  part.Build(grey, 3, cv::Rect(1000, 1000, 10, 10));  // misses the image
  EXPECT_TRUE(part.whole());
}

}  // namespace
}  // namespace mimic
