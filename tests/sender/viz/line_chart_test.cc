#include "sender/viz/line_chart.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

namespace mimic {
namespace {

int CountColor(const cv::Mat& img, const cv::Scalar& bgr) {
  int n = 0;
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      const auto& p = img.at<cv::Vec3b>(y, x);
      if (p[0] == bgr[0] && p[1] == bgr[1] && p[2] == bgr[2]) ++n;
    }
  }
  return n;
}

TEST(LineChartTest, DrawsEachSeriesInItsOwnColour) {
  Series a{"sin", {}, {}, {}}, b{"cos", {}, {}, {}};
  for (int i = 0; i <= 100; ++i) {
    a.x.push_back(i * 0.1);
    a.y.push_back(std::sin(i * 0.1));
    b.x.push_back(i * 0.1);
    b.y.push_back(std::cos(i * 0.1));
  }
  const cv::Mat img = DrawLineChart({a, b}, {.title = "t", .width = 640, .height = 240});
  ASSERT_EQ(img.cols, 640);
  ASSERT_EQ(img.rows, 240);
  EXPECT_GT(CountColor(img, PaletteColor(0)), 200);
  EXPECT_GT(CountColor(img, PaletteColor(1)), 200);
}

TEST(LineChartTest, RisingSeriesIsDrawnHigherOnTheRight) {
  Series s{"up", {0, 1, 2, 3}, {0, 1, 2, 3}, cv::Scalar(0, 0, 255)};
  const cv::Mat img = DrawLineChart({s}, {.width = 400, .height = 200, .legend = false});
  int left_y = -1, right_y = -1;
  for (int y = 0; y < img.rows; ++y) {
    const auto l = img.at<cv::Vec3b>(y, 80);
    const auto r = img.at<cv::Vec3b>(y, 360);
    if (l == cv::Vec3b(0, 0, 255) && left_y < 0) left_y = y;
    if (r == cv::Vec3b(0, 0, 255) && right_y < 0) right_y = y;
  }
  ASSERT_GE(left_y, 0);
  ASSERT_GE(right_y, 0);
  EXPECT_LT(right_y, left_y);  // image y grows downward
}

TEST(LineChartTest, NonFiniteValuesAndEmptyInputDoNotBreakDrawing) {
  Series s{"gappy", {0, 1, 2, 3}, {0, NAN, INFINITY, 1}, {}};
  EXPECT_FALSE(DrawLineChart({s}, {}).empty());
  EXPECT_FALSE(DrawLineChart({}, {}).empty());
}

TEST(LineChartTest, StacksKeepEveryImage) {
  cv::Mat a(10, 20, CV_8UC3, cv::Scalar(0, 0, 0)), b(5, 30, CV_8UC1, cv::Scalar(0));
  const cv::Mat v = StackVertical({a, b});
  EXPECT_EQ(v.rows, 15);
  EXPECT_EQ(v.cols, 30);
  const cv::Mat h = StackHorizontal({a, b});
  EXPECT_EQ(h.rows, 10);
  EXPECT_EQ(h.cols, 50);
}

TEST(LineChartTest, WritePngRoundTripsAndRefusesEmptyImages) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("chart_" + std::to_string(getpid()) + ".png"))
          .string();
  const cv::Mat img = DrawLineChart({}, {.width = 120, .height = 80});
  ASSERT_TRUE(WritePng(path, img).ok());
  const cv::Mat back = cv::imread(path);
  std::filesystem::remove(path);
  ASSERT_EQ(back.rows, 80);
  EXPECT_EQ(cv::norm(back, img, cv::NORM_INF), 0);
  EXPECT_FALSE(WritePng(path, cv::Mat()).ok());
}

}  // namespace
}  // namespace mimic
