// The detector on a real photograph (Debian facedetect's example portrait
// of Grace Hopper, 512×512) and on its own failure paths.
#include "sender/observe/landmark_detector.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <thread>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sender/observe/observation.h"

namespace mimic {
namespace {

constexpr char kPortrait[] = "/usr/share/doc/facedetect/examples/grace_hopper_512x512.jpg";

cv::Mat Portrait() {
  cv::Mat grey = cv::imread(kPortrait, cv::IMREAD_GRAYSCALE);
  // install-deps installs facedetect: a missing photo is a broken setup.
  EXPECT_FALSE(grey.empty()) << kPortrait << " missing (deploy/install-deps.sh)";
  return grey;
}

// One model load for the whole suite: it takes seconds.
class LandmarkDetectorTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto d = LandmarkDetector::Create();
    ASSERT_TRUE(d.ok()) << d.status().ToString();
    detector_ = std::move(d).value().release();
  }
  static void TearDownTestSuite() { delete detector_; }
  void SetUp() override { detector_->Reset(); }
  static LandmarkDetector* detector_;
};
LandmarkDetector* LandmarkDetectorTest::detector_ = nullptr;

Eigen::Vector2f Mean(const Landmarks& l, int first, int last) {
  Eigen::Vector2f s = Eigen::Vector2f::Zero();
  for (int i = first; i <= last; ++i) s += l.p[i];
  return s / static_cast<float>(last - first + 1);
}

TEST_F(LandmarkDetectorTest, FindsThePortraitsFaceWithPlausibleGeometry) {
  const cv::Mat grey = Portrait();
  const auto l = detector_->Detect(grey);
  ASSERT_TRUE(l.has_value());
  EXPECT_GT(l->detector_score, 0.0f);
  const ObserverSignals s = Measure(*l);
  // A 512 px head-and-shoulders portrait: the eyes' outer corners are a
  // fifth to a third of the image apart.
  EXPECT_GT(s.iod, 70.0f);
  EXPECT_LT(s.iod, 170.0f);
  const Eigen::Vector2f eyes = Mean(*l, 36, 47), nose = l->p[30], mouth = Mean(*l, 48, 67);
  EXPECT_LT(eyes.y(), nose.y());
  EXPECT_LT(nose.y(), mouth.y());
  // Subject's right eye on the image's left.
  EXPECT_LT(Mean(*l, 36, 41).x(), Mean(*l, 42, 47).x());
  // She faces the camera, eyes open, mouth closed.
  EXPECT_LT(std::abs(s.roll), 0.2f);
  EXPECT_GT(s.ear_l, 0.15f);
  EXPECT_GT(s.ear_r, 0.15f);
  EXPECT_LT(s.mouth_open, 0.2f);
  // Every point lies inside the image.
  for (const auto& p : l->p) {
    EXPECT_GE(p.x(), 0);
    EXPECT_GE(p.y(), 0);
    EXPECT_LT(p.x(), grey.cols);
    EXPECT_LT(p.y(), grey.rows);
  }
}

TEST_F(LandmarkDetectorTest, FindsAHundredPixelFaceInALargerFrame) {
  const cv::Mat grey = Portrait();
  const auto big = detector_->Detect(grey);
  ASSERT_TRUE(big.has_value());
  // Shrink so the detector's box is 100 px wide, and paste off-centre into
  // a 640×480 grey frame.
  const double scale = 100.0 / big->box_w;
  cv::Mat small;
  cv::resize(grey, small, cv::Size(), scale, scale, cv::INTER_AREA);
  cv::Mat frame(480, 640, CV_8UC1, cv::Scalar(128));
  ASSERT_LT(small.cols, 290);
  small.copyTo(frame(cv::Rect(340, 185, small.cols, small.rows)));
  detector_->Reset();
  const auto l = detector_->Detect(frame);
  ASSERT_TRUE(l.has_value());
  EXPECT_NEAR(Measure(*l).iod, Measure(*big).iod * scale, 6.0);
  EXPECT_GT(l->box_x, 340);
}

// A 1280x720 frame: the whole-frame search scans a copy reduced to 640 px
// wide first. `side` is the pasted portrait's side, pixels.
cv::Mat WideFrame(const cv::Mat& portrait, int side) {
  cv::Mat resized;
  cv::resize(portrait, resized, cv::Size(side, side), 0, 0,
             side < portrait.cols ? cv::INTER_AREA : cv::INTER_LINEAR);
  cv::Mat frame(720, 1280, CV_8UC1, cv::Scalar(128));
  resized.copyTo(frame(cv::Rect(700, 720 - side, side, side)));
  return frame;
}

// The reduced copy finds the box; the points are fitted on the frame
// itself, so they agree with the portrait's own to a small fraction of the
// eyes' distance.
TEST_F(LandmarkDetectorTest, FindsALargeFaceInAWideFrameWithTheFramesPrecision) {
  constexpr float kToleranceIod = 0.04f;
  const cv::Mat grey = Portrait();
  const auto own = detector_->Detect(grey);
  ASSERT_TRUE(own.has_value());
  detector_->Reset();
  const int64_t before = detector_->full_searches();
  const auto l = detector_->Detect(WideFrame(grey, grey.cols));
  ASSERT_TRUE(l.has_value());
  EXPECT_EQ(detector_->full_searches(), before + 1);
  const float iod = Measure(*own).iod;
  float mean = 0;
  const Eigen::Vector2f shift(700, 720 - grey.rows);
  for (int i = 0; i < kNumLandmarks; ++i) mean += (l->p[i] - shift - own->p[i]).norm();
  mean /= kNumLandmarks;
  EXPECT_LT(mean, kToleranceIod * iod);
}

// A face too small for the reduced copy is still found: the frame is then
// scanned at its own scale.
TEST_F(LandmarkDetectorTest, FindsAHundredPixelFaceInAWideFrame) {
  const cv::Mat grey = Portrait();
  const auto big = detector_->Detect(grey);
  ASSERT_TRUE(big.has_value());
  detector_->Reset();
  const int side = static_cast<int>(std::lround(grey.cols * 100.0 / big->box_w));
  const auto l = detector_->Detect(WideFrame(grey, side));
  ASSERT_TRUE(l.has_value());
  EXPECT_NEAR(l->box_w, 100, 15);
  EXPECT_GT(l->box_x, 700);
}

TEST(LandmarkDetectorSmallFaceTest, UpsamplesToFindFacesSmallerThanItsWindow) {
  const cv::Mat grey = Portrait();
  LandmarkDetectorOptions o;
  o.min_face_px = 30;
  auto detector = LandmarkDetector::Create(o);
  ASSERT_TRUE(detector.ok());
  const auto big = (*detector)->Detect(grey);
  ASSERT_TRUE(big.has_value());
  const double scale = 40.0 / big->box_w;
  cv::Mat small;
  cv::resize(grey, small, cv::Size(), scale, scale, cv::INTER_AREA);
  cv::Mat frame(240, 320, CV_8UC1, cv::Scalar(128));
  small.copyTo(frame(cv::Rect(100, 60, small.cols, small.rows)));
  (*detector)->Reset();
  const auto l = (*detector)->Detect(frame);
  ASSERT_TRUE(l.has_value());
  EXPECT_NEAR(l->box_w, 40, 8);
}

TEST_F(LandmarkDetectorTest, FollowsAMovingFaceFromItsPreviousBox) {
  const cv::Mat grey = Portrait();
  const int64_t searches = detector_->full_searches();
  const auto first = detector_->Detect(grey);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(detector_->full_searches(), searches + 1);
  // The same face 15 px to the right and down: found in the crop, no new
  // full-frame search, the points moved with it.
  cv::Mat shifted(grey.size(), CV_8UC1, cv::Scalar(128));
  grey(cv::Rect(0, 0, grey.cols - 15, grey.rows - 15))
      .copyTo(shifted(cv::Rect(15, 15, grey.cols - 15, grey.rows - 15)));
  const auto second = detector_->Detect(shifted);
  ASSERT_TRUE(second.has_value());
  EXPECT_EQ(detector_->full_searches(), searches + 1);
  const Eigen::Vector2f moved = Mean(*second, 36, 47) - Mean(*first, 36, 47);
  EXPECT_NEAR(moved.x(), 15, 3);
  EXPECT_NEAR(moved.y(), 15, 3);
}

// The largest distance between two readings' points, pixels.
float Farthest(const Landmarks& a, const Landmarks& b) {
  float worst = 0;
  for (int i = 0; i < kNumLandmarks; ++i) worst = std::max(worst, (a.p[i] - b.p[i]).norm());
  return worst;
}

// The portrait shrunk into a 400×300 frame (a face ~140 px wide, as in a
// call's video), moved right by `dx` pixels.
cv::Mat CallSizedFrame(const cv::Mat& portrait, int dx) {
  cv::Mat small;
  cv::resize(portrait, small, cv::Size(280, 280), 0, 0, cv::INTER_AREA);
  cv::Mat frame(300, 400, CV_8UC1, cv::Scalar(128));
  small.copyTo(frame(cv::Rect(40 + dx, 10, small.cols, small.rows)));
  return frame;
}

// Tracking, the detector's box steps with the crop it searches; the crop
// stays put while the face does, so once tracking (the first frame is a
// whole-frame search) the same frame reads the same every time.
TEST_F(LandmarkDetectorTest, AStillFaceReadsTheSameEveryFrame) {
  const cv::Mat frame = CallSizedFrame(Portrait(), 0);
  ASSERT_TRUE(detector_->Detect(frame).has_value());
  const auto first = detector_->Detect(frame);
  ASSERT_TRUE(first.has_value());
  for (int i = 0; i < 20; ++i) {
    const auto again = detector_->Detect(frame);
    ASSERT_TRUE(again.has_value());
    EXPECT_LT(Farthest(*again, *first), 0.5f) << "frame " << i + 1;
  }
}

// ... and a face that moves a pixel a frame is followed, not held: the
// points keep up with it within a pixel or two.
TEST_F(LandmarkDetectorTest, AFaceMovingSlowlyIsFollowedNotHeld) {
  const cv::Mat portrait = Portrait();
  const auto start = detector_->Detect(CallSizedFrame(portrait, 0));
  ASSERT_TRUE(start.has_value());
  for (int dx = 1; dx <= 30; ++dx) {
    const auto l = detector_->Detect(CallSizedFrame(portrait, dx));
    ASSERT_TRUE(l.has_value());
    const Eigen::Vector2f moved = Mean(*l, 0, kNumLandmarks - 1) - Mean(*start, 0, kNumLandmarks - 1);
    EXPECT_NEAR(moved.x(), dx, 2.0f) << "moved " << dx << " px";
    EXPECT_NEAR(moved.y(), 0, 2.0f) << "moved " << dx << " px";
  }
}

TEST_F(LandmarkDetectorTest, ALostFaceIsSearchedForInTheWholeFrameAgain) {
  const cv::Mat grey = Portrait();
  ASSERT_TRUE(detector_->Detect(grey).has_value());
  const cv::Mat blank(grey.size(), CV_8UC1, cv::Scalar(90));
  EXPECT_FALSE(detector_->Detect(blank).has_value());
  const int64_t before = detector_->full_searches();
  ASSERT_TRUE(detector_->Detect(grey).has_value());
  EXPECT_EQ(detector_->full_searches(), before + 1);
}

TEST_F(LandmarkDetectorTest, ImagesItCannotReadFindNothing) {
  const cv::Mat grey = Portrait();
  cv::Mat colour;
  cv::cvtColor(grey, colour, cv::COLOR_GRAY2BGR);
  EXPECT_FALSE(detector_->Detect(colour).has_value());
  EXPECT_FALSE(detector_->Detect(cv::Mat()).has_value());
  EXPECT_FALSE(detector_->Detect(cv::Mat(8, 8, CV_8UC1, cv::Scalar(0))).has_value());
}

TEST(LandmarkDetectorCreateTest, MissingModelIsNotFoundNamingThePath) {
  LandmarkDetectorOptions o;
  o.model_path = "/nonexistent/shape_predictor.dat";
  const auto d = LandmarkDetector::Create(o);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.status().code(), StatusCode::kNotFound);
  EXPECT_NE(d.status().message().find(o.model_path), std::string::npos);
}

TEST(LandmarkDetectorCreateTest, GarbageModelIsCorruptNamingThePath) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "mimic_bad_shape_predictor.dat").string();
  {
    std::ofstream f(path, std::ios::binary);
    f << "this is not a dlib shape predictor";
  }
  LandmarkDetectorOptions o;
  o.model_path = path;
  const auto d = LandmarkDetector::Create(o);
  std::remove(path.c_str());
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.status().code(), StatusCode::kCorrupt);
  EXPECT_NE(d.status().message().find(path), std::string::npos);
}

TEST(LandmarkDetectorCreateTest, OutOfRangeOptionsAreRefused) {
  LandmarkDetectorOptions o;
  o.crop_factor = 1.0f;
  EXPECT_EQ(LandmarkDetector::Create(o).status().code(), StatusCode::kInvalidArgument);
  o = {};
  o.crop_hold = 0.5f;
  EXPECT_EQ(LandmarkDetector::Create(o).status().code(), StatusCode::kInvalidArgument);
  o = {};
  o.redetect_every = 0;
  EXPECT_EQ(LandmarkDetector::Create(o).status().code(), StatusCode::kInvalidArgument);
}

// Following: a detector that scans every fifth frame and carries the box
// on the points in between.
std::unique_ptr<LandmarkDetector> Following() {
  LandmarkDetectorOptions o;
  o.redetect_every = 5;
  auto d = LandmarkDetector::Create(o);
  EXPECT_TRUE(d.ok()) << d.status().ToString();
  return d.ok() ? std::move(d).value() : nullptr;
}

TEST(LandmarkDetectorFollowingTest, AStillFaceIsScannedEveryFifthFrameAndReadsTheSame) {
  auto detector = Following();
  ASSERT_NE(detector, nullptr);
  const cv::Mat frame = CallSizedFrame(Portrait(), 0);
  const auto first = detector->Detect(frame);
  ASSERT_TRUE(first.has_value());
  for (int i = 1; i < 20; ++i) {
    const auto again = detector->Detect(frame);
    ASSERT_TRUE(again.has_value()) << "frame " << i;
    EXPECT_LT(Farthest(*again, *first), 0.5f) << "frame " << i;
  }
  EXPECT_EQ(detector->scans(), 4);
}

// Between scans the points carry the box: a face moving 2 px a frame is
// read where it is, its shape at least as steady as a scan of every frame
// reads it (whose boxes step with the HOG cells).
TEST(LandmarkDetectorFollowingTest, AMovingFaceIsReadWhereItIsAndAsSteadyAsScanning) {
  auto following = Following();
  ASSERT_NE(following, nullptr);
  auto scanning = LandmarkDetector::Create();
  ASSERT_TRUE(scanning.ok());
  const cv::Mat portrait = Portrait();
  const cv::Mat first = CallSizedFrame(portrait, 0);
  const auto start = following->Detect(first);
  ASSERT_TRUE(start.has_value());
  ASSERT_TRUE((*scanning)->Detect(first).has_value());
  const Eigen::Vector2f start_mean = Mean(*start, 0, kNumLandmarks - 1);
  // The largest change of a point relative to the points' mean.
  const auto shape_change = [&](const Landmarks& l) {
    const Eigen::Vector2f mean = Mean(l, 0, kNumLandmarks - 1);
    float worst = 0;
    for (int i = 0; i < kNumLandmarks; ++i) {
      worst = std::max(worst, ((l.p[i] - mean) - (start->p[i] - start_mean)).norm());
    }
    return worst;
  };
  float followed_worst = 0, scanned_worst = 0;
  for (int dx = 2; dx <= 60; dx += 2) {
    const cv::Mat frame = CallSizedFrame(portrait, dx);
    const auto l = following->Detect(frame);
    const auto scanned = (*scanning)->Detect(frame);
    ASSERT_TRUE(l.has_value()) << "moved " << dx << " px";
    ASSERT_TRUE(scanned.has_value()) << "moved " << dx << " px";
    const Eigen::Vector2f moved = Mean(*l, 0, kNumLandmarks - 1) - start_mean;
    EXPECT_NEAR(moved.x(), dx, 2.0f) << "moved " << dx << " px";
    EXPECT_NEAR(moved.y(), 0, 2.0f) << "moved " << dx << " px";
    followed_worst = std::max(followed_worst, shape_change(*l));
    scanned_worst = std::max(scanned_worst, shape_change(*scanned));
  }
  EXPECT_LE(followed_worst, scanned_worst);
  EXPECT_LE(following->scans(), 31 / 5 + 1);
}

// A face that leaves is reported gone by the next scan at the latest, and
// found again when it returns.
TEST(LandmarkDetectorFollowingTest, AFaceThatLeavesIsGoneByTheNextScan) {
  auto detector = Following();
  ASSERT_NE(detector, nullptr);
  const cv::Mat frame = CallSizedFrame(Portrait(), 0);
  ASSERT_TRUE(detector->Detect(frame).has_value());
  ASSERT_TRUE(detector->Detect(frame).has_value());
  const cv::Mat blank(frame.size(), CV_8UC1, cv::Scalar(90));
  bool gone = false;
  for (int i = 0; i < 5 && !gone; ++i) gone = !detector->Detect(blank).has_value();
  EXPECT_TRUE(gone);
  EXPECT_TRUE(detector->Detect(frame).has_value());
}

// Detectors alive at once share one copy of the model; each on its own
// thread, at the same time, they read the same face the same way.
TEST_F(LandmarkDetectorTest, TwoDetectorsOnTwoThreadsAgree) {
  const cv::Mat grey = Portrait();
  auto other = LandmarkDetector::Create();
  ASSERT_TRUE(other.ok()) << other.status().ToString();
  std::optional<Landmarks> a, b;
  std::thread t([&] {
    for (int i = 0; i < 5; ++i) a = (*other)->Detect(grey);
  });
  for (int i = 0; i < 5; ++i) b = detector_->Detect(grey);
  t.join();
  ASSERT_TRUE(a.has_value());
  ASSERT_TRUE(b.has_value());
  for (int i = 0; i < kNumLandmarks; ++i) {
    EXPECT_LT((a->p[i] - b->p[i]).norm(), 1e-3f) << "point " << i;
  }
}

}  // namespace
}  // namespace mimic
