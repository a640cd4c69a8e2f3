// ObservedFaceStage on a real photograph (Debian facedetect's portrait of
// Grace Hopper): the frame's own landmarks set both lids and its fit the
// taught controls; without a face the views' values stand; the wait is
// reported.
#include "sender/pipeline/observed_face_stage.h"

#include <optional>

#include <chrono>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "sender/observe/brow_level.h"
#include "sender/observe/landmark_detector.h"
#include "sender/observe/observation.h"

namespace mimic {
namespace {

constexpr char kPortrait[] = "/usr/share/doc/facedetect/examples/grace_hopper_512x512.jpg";

// Open 0.40, half 0.30, shut 0.15 for both eyes: the portrait's eyes
// (~0.3) read as half shut, so the lids visibly come from them.
EyeAperture Aperture() {
  return EyeAperture(EyeRange{0.40f, 0.30f, 0.15f}, EyeRange{0.40f, 0.30f, 0.15f});
}

class ObservedFaceStageTest : public ::testing::Test {
 protected:
  void SetUp() override {
    portrait_ = cv::imread(kPortrait, cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(portrait_.empty()) << kPortrait << " missing (deploy/install-deps.sh)";
    Make({});
    // The portrait's readings, as the stage's observer takes them.
    auto detector = LandmarkDetector::Create();
    ASSERT_TRUE(detector.ok()) << detector.status().ToString();
    const auto l = (*detector)->Detect(portrait_);
    ASSERT_TRUE(l.has_value());
    signals_ = Measure(*l);
  }
  void Make(LandmarkFitter fitter, MouthAperture mouth = {}, BrowLevel brows = {},
            SmileWidth smile = {}) {
    auto detector = LandmarkDetector::Create();
    ASSERT_TRUE(detector.ok()) << detector.status().ToString();
    // A generous wait: the test machine may be busy; the stage must get
    // the frame's own landmarks.
    stage_ = std::make_unique<ObservedFaceStage>(
        std::make_unique<FrameObserver>(std::move(*detector), std::move(fitter)), Aperture(), mouth,
        brows, smile, std::chrono::seconds(20));
  }
  MotorVector Run(const cv::Mat& grey, int64_t index, MotorVector y) {
    Frame frame;
    frame.grey = grey;
    frame.index = index;
    stage_->OnFrame(frame);
    stage_->OnMapped(frame, PerceptualState(), &y);
    return y;
  }
  cv::Mat portrait_;
  ObserverSignals signals_;
  std::unique_ptr<ObservedFaceStage> stage_;
};

TEST_F(ObservedFaceStageTest, TheFramesOwnLandmarksSetBothLids) {
  MotorVector views = NeutralMotorVector();
  views[kUpperEyelidL] = 0.9f;
  views[kUpperEyelidR] = 0.0f;
  views[kJawOpen] = 0.3f;
  const MotorVector y = Run(portrait_, 0, views);
  const ObserverSignals& s = signals_;
  EXPECT_NEAR(y[kUpperEyelidL], Aperture().LidLeft(s.ear_l), 1e-5);
  EXPECT_NEAR(y[kUpperEyelidR], Aperture().LidRight(s.ear_r), 1e-5);
  EXPECT_GT(y[kUpperEyelidR], 0.05f);  // not the views' 0
  EXPECT_LT(y[kUpperEyelidL], 0.85f);  // nor their 0.9
  EXPECT_FLOAT_EQ(y[kJawOpen], 0.3f);  // the other controls are the views'
  EXPECT_EQ(stage_->stats().on_time, 1);
  EXPECT_GT(stage_->TakeWaitMicros(), 0);
  EXPECT_EQ(stage_->TakeWaitMicros(), 0);  // taken
}

// Given the person's closed-mouth reading, the frame's own mouth opening
// sets the jaw (the portrait smiles with parted lips).
TEST_F(ObservedFaceStageTest, WithThePersonsClosedMouthTheFramesOwnMouthOpeningSetsTheJaw) {
  const MouthAperture mouth(0.0f);
  Make({}, mouth);
  MotorVector views = NeutralMotorVector();
  views[kJawOpen] = 0.9f;
  const MotorVector y = Run(portrait_, 0, views);
  const ObserverSignals& s = signals_;
  EXPECT_NEAR(y[kJawOpen], mouth.Jaw(s.mouth_open), 1e-5);
  EXPECT_LT(y[kJawOpen], 0.5f) << "not the views' 0.9";
}

// Given the person's usual brow height, the frame's brows set how high each
// side's frontalis stand; the views' difference between inner and outer
// stays.
TEST_F(ObservedFaceStageTest, WithThePersonsUsualBrowsTheFramesBrowsSetTheFrontalisLevel) {
  const ObserverSignals& s = signals_;
  // Rests 0.02 IOD under the portrait's brows: raised by about 0.2.
  const BrowLevel brows(s.brow_l - 0.02f, s.brow_r - 0.02f);
  Make({}, {}, brows);
  MotorVector views = NeutralMotorVector();
  views[kFrontalisInnerL] = 0.8f;
  views[kFrontalisOuterL] = 0.6f;
  const MotorVector y = Run(portrait_, 0, views);
  EXPECT_NEAR(0.5f * (y[kFrontalisInnerL] + y[kFrontalisOuterL]), brows.Left(s.brow_l), 1e-5);
  EXPECT_NEAR(y[kFrontalisInnerL] - y[kFrontalisOuterL], 0.2f, 1e-5);
  EXPECT_NEAR(0.5f * (y[kFrontalisInnerR] + y[kFrontalisOuterR]), brows.Right(s.brow_r), 1e-5);
  EXPECT_NEAR(brows.Left(s.brow_l), 0.02f / BrowLevel::kRaisePerFrontalis, 1e-4);
}

// Given the person's mouth width at rest, the frame's width sets how far
// both zygomatics stand; the fit's difference between the sides stays.
TEST_F(ObservedFaceStageTest, WithThePersonsRestingMouthTheFramesWidthSetsTheSmileLevel) {
  const ObserverSignals& s = signals_;
  // A rest 0.063 IOD narrower than the portrait's mouth: a smile of 0.3.
  const SmileWidth smile(s.mouth_width - 0.3f * SmileWidth::kWidthPerZygomatic);
  Make([](const Landmarks&) -> std::optional<LandmarkFit> {
    MotorVector y = NeutralMotorVector();
    y[kZygomaticMajorL] = 0.9f;
    y[kZygomaticMajorR] = 0.7f;
    return LandmarkFit{y};
  }, {}, {}, smile);
  const MotorVector y = Run(portrait_, 0, NeutralMotorVector());
  EXPECT_NEAR(0.5f * (y[kZygomaticMajorL] + y[kZygomaticMajorR]), 0.3f, 1e-4);
  EXPECT_NEAR(y[kZygomaticMajorL] - y[kZygomaticMajorR], 0.2f, 1e-5);
}

// A fitter's motor vector sets the taught controls (yaw, pitch, smile),
// nothing else; it ran on the observer's thread with the frame's points.
TEST_F(ObservedFaceStageTest, TheFramesFitSetsTheTaughtControls) {
  int fitted = 0;
  Make([&fitted](const Landmarks& l) -> std::optional<LandmarkFit> {
    ++fitted;
    EXPECT_GT(l.p[45].x(), l.p[36].x());
    MotorVector y = NeutralMotorVector();
    y[kZygomaticMajorL] = y[kZygomaticMajorR] = 0.8f;
    y[kHeadYaw] = 0.2f;
    y[kJawOpen] = 1.0f;  // not taught: ignored
    return LandmarkFit{y};
  });
  MotorVector views = NeutralMotorVector();
  views[kJawOpen] = 0.3f;
  const MotorVector y = Run(portrait_, 0, views);
  EXPECT_EQ(fitted, 1);
  EXPECT_FLOAT_EQ(y[kZygomaticMajorL], 0.8f);
  EXPECT_FLOAT_EQ(y[kZygomaticMajorR], 0.8f);
  EXPECT_FLOAT_EQ(y[kHeadYaw], 0.2f);
  EXPECT_FLOAT_EQ(y[kJawOpen], 0.3f);
  EXPECT_EQ(stage_->stats().fitted, 1);
}

// The far face draws a pitched head's narrower eye itself: the same
// landmarks with the head pitched read as more open lids, as the aspect
// ratio over the far face's narrowing at that pitch.
TEST_F(ObservedFaceStageTest, APitchedHeadsEyesReadWithoutTheFarFacesNarrowing) {
  const ObserverSignals& s = signals_;
  MotorVector views = NeutralMotorVector();
  views[kHeadPitch] = 0.3f;
  const MotorVector y = Run(portrait_, 0, views);
  const float narrowing = FarEyeAspectAtPitch(0.3f);
  EXPECT_NEAR(y[kUpperEyelidL], Aperture().LidLeft(s.ear_l / narrowing), 1e-5);
  EXPECT_NEAR(y[kUpperEyelidR], Aperture().LidRight(s.ear_r / narrowing), 1e-5);
  EXPECT_LT(y[kUpperEyelidL], Aperture().LidLeft(s.ear_l) - 0.05f);
  EXPECT_LT(y[kUpperEyelidR], Aperture().LidRight(s.ear_r) - 0.05f);
}

TEST_F(ObservedFaceStageTest, WithoutAFaceTheViewsLidsStand) {
  MotorVector views = NeutralMotorVector();
  views[kUpperEyelidL] = 0.4f;
  views[kUpperEyelidR] = 0.6f;
  const MotorVector y = Run(cv::Mat(portrait_.size(), CV_8UC1, cv::Scalar(128)), 0, views);
  EXPECT_FLOAT_EQ(y[kUpperEyelidL], 0.4f);
  EXPECT_FLOAT_EQ(y[kUpperEyelidR], 0.6f);
  EXPECT_EQ(stage_->stats().views_only, 1);
}

}  // namespace
}  // namespace mimic
