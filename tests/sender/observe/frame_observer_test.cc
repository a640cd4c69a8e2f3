// FrameObserver: the landmark observer on its own thread, on a real
// photograph (Debian facedetect's portrait of Grace Hopper).
#include "sender/observe/frame_observer.h"

#include <chrono>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "sender/observe/landmark_detector.h"

namespace mimic {
namespace {

using std::chrono::microseconds;
using std::chrono::seconds;

constexpr char kPortrait[] = "/usr/share/doc/facedetect/examples/grace_hopper_512x512.jpg";

class FrameObserverTest : public ::testing::Test {
 protected:
  void SetUp() override {
    portrait_ = cv::imread(kPortrait, cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(portrait_.empty()) << kPortrait << " missing (deploy/install-deps.sh)";
    auto detector = LandmarkDetector::Create();
    ASSERT_TRUE(detector.ok()) << detector.status().ToString();
    observer_ = std::make_unique<FrameObserver>(std::move(*detector));
  }
  cv::Mat portrait_;
  std::unique_ptr<FrameObserver> observer_;
};

TEST_F(FrameObserverTest, AwaitGivesTheSubmittedFramesLandmarks) {
  observer_->Submit(7, portrait_);
  const auto seen = observer_->Await(7, seconds(10));
  ASSERT_TRUE(seen.has_value());
  EXPECT_EQ(seen->index, 7);
  ASSERT_TRUE(seen->landmarks.has_value());
  EXPECT_GT(seen->landmarks->p[45].x(), seen->landmarks->p[36].x());  // outer eye corners
  ASSERT_TRUE(observer_->Latest().has_value());
  EXPECT_EQ(observer_->Latest()->index, 7);
  const FrameObserverStats s = observer_->stats();
  EXPECT_EQ(s.submitted, 1);
  EXPECT_EQ(s.observed, 1);
  EXPECT_EQ(s.found, 1);
}

TEST_F(FrameObserverTest, AFrameWithoutAFaceIsObservedAsNone) {
  observer_->Submit(0, cv::Mat(portrait_.size(), CV_8UC1, cv::Scalar(128)));
  const auto seen = observer_->Await(0, seconds(10));
  ASSERT_TRUE(seen.has_value());
  EXPECT_FALSE(seen->landmarks.has_value());
  EXPECT_EQ(observer_->stats().found, 0);
}

// A frame that was never submitted is not waited for; one replaced while
// waiting is counted as skipped and not returned.
TEST_F(FrameObserverTest, OnlyAFrameStillComingIsWaitedFor) {
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(observer_->Await(3, seconds(10)).has_value());
  EXPECT_LT(std::chrono::steady_clock::now() - t0, seconds(1));
  for (int i = 0; i < 5; ++i) observer_->Submit(i, portrait_);
  const auto last = observer_->Await(4, seconds(20));
  ASSERT_TRUE(last.has_value());
  EXPECT_EQ(last->index, 4);
  const FrameObserverStats s = observer_->stats();
  EXPECT_EQ(s.submitted, 5);
  EXPECT_EQ(s.observed + s.skipped, 5);
  EXPECT_GE(s.skipped, 1);  // five frames in a row cannot all wait their turn
}

}  // namespace
}  // namespace mimic
