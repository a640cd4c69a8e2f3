// The upright observer on a real photograph (Debian facedetect's portrait of
// Grace Hopper) rolled by OpenCV: where its points land, when it turns the
// frame and when it stops.
#include "sender/observe/upright_detector.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sender/observe/observation.h"

namespace mimic {
namespace {

constexpr char kPortrait[] = "/usr/share/doc/facedetect/examples/grace_hopper_512x512.jpg";
constexpr double kPi = 3.14159265358979323846;
// dlib's points are whole pixels of the frame it fits; turned back they
// carry that rounding and the interpolation of the turned frame.
constexpr float kPointTolerancePx = 3.0f;
// The fitted roll's wander between fits of one face (radians).
constexpr float kRollTolerance = 0.03f;

// The portrait halved: a face box of ~100 px, the real clips' size, where
// the turned window is upsampled 2x.
cv::Mat Portrait() {
  cv::Mat grey = cv::imread(kPortrait, cv::IMREAD_GRAYSCALE);
  EXPECT_FALSE(grey.empty()) << kPortrait << " missing (deploy/install-deps.sh)";
  if (grey.empty()) return grey;
  cv::Mat half;
  cv::resize(grey, half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  return half;
}

// `grey` rolled clockwise by `roll` radians about its centre (the observer's
// +ve roll), same size, and the map that took its pixels there.
cv::Mat Rolled(const cv::Mat& grey, float roll, cv::Mat* map) {
  const cv::Point2f centre(grey.cols / 2.0f, grey.rows / 2.0f);
  *map = cv::getRotationMatrix2D(centre, -roll * 180.0 / kPi, 1.0);
  cv::Mat out;
  cv::warpAffine(grey, out, *map, grey.size(), cv::INTER_CUBIC, cv::BORDER_REPLICATE);
  return out;
}

Eigen::Vector2f Apply(const cv::Mat& m, const Eigen::Vector2f& p) {
  return Eigen::Vector2f(static_cast<float>(m.at<double>(0, 0) * p.x() +
                                            m.at<double>(0, 1) * p.y() + m.at<double>(0, 2)),
                         static_cast<float>(m.at<double>(1, 0) * p.x() +
                                            m.at<double>(1, 1) * p.y() + m.at<double>(1, 2)));
}

// Median distance between corresponding points, pixels.
float MedianDistance(const Landmarks& a, const Landmarks& b) {
  std::vector<float> d;
  for (int i = 0; i < kNumLandmarks; ++i) d.push_back((a.p[i] - b.p[i]).norm());
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

std::unique_ptr<LandmarkDetector> Plain() {
  auto d = LandmarkDetector::Create();
  EXPECT_TRUE(d.ok()) << d.status().ToString();
  return d.ok() ? std::move(d).value() : nullptr;
}

class UprightDetectorTest : public ::testing::Test {
 protected:
  // Keeps the 100 MB model loaded across the tests (detectors share it).
  static void SetUpTestSuite() { keep_ = Plain().release(); }
  static void TearDownTestSuite() { delete keep_; }
  void SetUp() override {
    plain_ = Plain();
    ASSERT_NE(plain_, nullptr);
    auto inner = Plain();
    ASSERT_NE(inner, nullptr);
    upright_ = std::make_unique<UprightDetector>(std::move(inner));
    portrait_ = Portrait();
    ASSERT_FALSE(portrait_.empty());
    const auto face = plain_->Detect(portrait_);
    ASSERT_TRUE(face.has_value());
    upright_face_ = *face;
    plain_->Reset();
  }
  std::unique_ptr<LandmarkDetector> plain_;
  std::unique_ptr<UprightDetector> upright_;
  cv::Mat portrait_;
  Landmarks upright_face_;
  static LandmarkDetector* keep_;
};
LandmarkDetector* UprightDetectorTest::keep_ = nullptr;

TEST_F(UprightDetectorTest, AnUprightFaceReadsAsThePlainDetectorReadsIt) {
  ASSERT_LT(std::abs(Measure(upright_face_).roll), UprightDetector::kUprightRoll);
  const auto face = upright_->Detect(portrait_);
  ASSERT_TRUE(face.has_value());
  EXPECT_EQ(upright_->turn(), 0.0f);
  for (int i = 0; i < kNumLandmarks; ++i)
    EXPECT_EQ(face->p[i], upright_face_.p[i]) << "point " << i;
}

TEST_F(UprightDetectorTest, ARolledFacesPointsLandWhereTheUprightOnesWereRolledTo) {
  constexpr float kRoll = 0.35f;  // 20°
  cv::Mat map;
  const cv::Mat rolled = Rolled(portrait_, kRoll, &map);
  const auto face = upright_->Detect(rolled);
  ASSERT_TRUE(face.has_value());
  // The portrait's head is not quite level itself.
  const float truth = kRoll + Measure(upright_face_).roll;
  EXPECT_NEAR(upright_->turn(), truth, kRollTolerance);
  Landmarks expected = upright_face_;
  for (Eigen::Vector2f& p : expected.p) p = Apply(map, p);
  EXPECT_LT(MedianDistance(*face, expected), kPointTolerancePx);
  EXPECT_NEAR(Measure(*face).roll, truth, kRollTolerance);
  // The box, turned back, is still around the eyes.
  const Eigen::Vector2f eyes = 0.5f * (face->p[36] + face->p[45]);
  EXPECT_GT(eyes.x(), face->box_x);
  EXPECT_LT(eyes.x(), face->box_x + face->box_w);
  EXPECT_GT(eyes.y(), face->box_y);
  EXPECT_LT(eyes.y(), face->box_y + face->box_h);
}

TEST_F(UprightDetectorTest, AHeadComingBackUprightIsNoLongerTurned) {
  cv::Mat map;
  ASSERT_TRUE(upright_->Detect(Rolled(portrait_, 0.35f, &map)).has_value());
  ASSERT_GT(upright_->turn(), 0.2f);
  const auto face = upright_->Detect(portrait_);
  ASSERT_TRUE(face.has_value());
  EXPECT_EQ(upright_->turn(), 0.0f);
  for (int i = 0; i < kNumLandmarks; ++i)
    EXPECT_EQ(face->p[i], upright_face_.p[i]) << "point " << i;
}

// The plain detector's eyes wander as the head rolls (the predictor starts
// from an upright shape); turned upright they stay near the upright
// reading.
TEST_F(UprightDetectorTest, ARolledFacesEyesReadCloserToItsUprightEyesThanThePlainDetectors) {
  const ObserverSignals level = Measure(upright_face_);
  float plain_error = 0, upright_error = 0;
  for (float roll : {0.27f, 0.35f, 0.45f, 0.55f}) {
    cv::Mat map;
    const cv::Mat rolled = Rolled(portrait_, roll, &map);
    plain_->Reset();
    upright_->Reset();
    const auto p = plain_->Detect(rolled);
    const auto u = upright_->Detect(rolled);
    ASSERT_TRUE(p.has_value() && u.has_value()) << "roll " << roll;
    const ObserverSignals ps = Measure(*p), us = Measure(*u);
    plain_error += std::abs(ps.ear_l - level.ear_l) + std::abs(ps.ear_r - level.ear_r);
    upright_error += std::abs(us.ear_l - level.ear_l) + std::abs(us.ear_r - level.ear_r);
  }
  EXPECT_LT(upright_error, 0.8f * plain_error)
      << "mean |EAR error| upright " << upright_error / 8 << ", plain " << plain_error / 8;
}

TEST_F(UprightDetectorTest, ASmallWanderOfRollKeepsTheTurn) {
  cv::Mat map;
  ASSERT_TRUE(upright_->Detect(Rolled(portrait_, 0.35f, &map)).has_value());
  const float turn = upright_->turn();
  ASSERT_TRUE(upright_->Detect(Rolled(portrait_, 0.35f + 0.5f * UprightDetector::kRollHold, &map))
                  .has_value());
  EXPECT_EQ(upright_->turn(), turn);
}

TEST_F(UprightDetectorTest, AFrameWithNoFaceFindsNothingAndForgetsTheTurn) {
  cv::Mat map;
  ASSERT_TRUE(upright_->Detect(Rolled(portrait_, 0.35f, &map)).has_value());
  const cv::Mat blank(portrait_.size(), CV_8UC1, cv::Scalar(128));
  EXPECT_FALSE(upright_->Detect(blank).has_value());
  EXPECT_EQ(upright_->turn(), 0.0f);
}

}  // namespace
}  // namespace mimic
