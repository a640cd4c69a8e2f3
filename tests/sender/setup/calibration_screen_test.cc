// The live calibration screen as a picture (no display needed): the
// progress bar fills with the session, the countdown badge appears only
// once the session runs, the camera preview is mirrored, a lost face is
// flagged over the preview.
#include "sender/setup/calibration_screen.h"

#include <gtest/gtest.h>

namespace mimic {
namespace {

using Stage = CalibrationScreenState::Stage;

// The screen's colours (RGB), as calibration_screen.cc draws them.
const cv::Vec3b kPanel(42, 46, 52);
const cv::Vec3b kDone(80, 200, 90);
const cv::Vec3b kCurrent(255, 160, 40);
const cv::Vec3b kBadge(16, 18, 20);

CalibrationScreenState Session(double progress, int target) {
  CalibrationScreenState s;
  s.stage = Stage::kSession;
  s.target_names = {"neutral", "smile", "surprise", "blink"};
  s.target = target;
  s.step.phase = ModelDrivenSession::Phase::kCountdown;
  s.step.target = target;
  s.step.remaining_s = 2.5;
  s.step.progress = progress;
  s.prompt = TargetPrompt(s.target_names[target]);
  return s;
}

int CountPixels(const cv::Mat& img, const cv::Rect& r, const cv::Vec3b& c) {
  int n = 0;
  for (int y = r.y; y < r.y + r.height; ++y) {
    for (int x = r.x; x < r.x + r.width; ++x) n += img.at<cv::Vec3b>(y, x) == c;
  }
  return n;
}

TEST(CalibrationScreenTest, ProgressBarFillsTheExpressionsDoneAndPartOfTheCurrentOne) {
  CalibrationScreen screen(1200, 700);
  // Four expressions; half-way through the third.
  const cv::Mat img = screen.Draw(Session(2.5 / 4, 2));
  ASSERT_EQ(img.size(), cv::Size(1200, 700));
  const cv::Rect bar = screen.progress_bar();
  const int y = bar.y + bar.height / 2;
  const double seg = bar.width / 4.0;
  auto at = [&](double segments) {
    return img.at<cv::Vec3b>(y, bar.x + static_cast<int>(segments * seg));
  };
  EXPECT_EQ(at(0.5), kDone);
  EXPECT_EQ(at(1.5), kDone);
  EXPECT_EQ(at(2.2), kCurrent);
  EXPECT_EQ(at(2.8), kPanel);
  EXPECT_EQ(at(3.5), kPanel);
}

TEST(CalibrationScreenTest, CountdownBadgeOnlyOnceTheSessionRuns) {
  CalibrationScreen screen(1200, 700);
  const cv::Rect p = screen.target_panel();
  const cv::Rect corner(p.x + p.width - 180, p.y, 180, 180);
  CalibrationScreenState finding = Session(0, 0);
  finding.stage = Stage::kFindingFace;
  EXPECT_EQ(CountPixels(screen.Draw(finding), corner, kBadge), 0);
  EXPECT_GT(CountPixels(screen.Draw(Session(0.1, 0)), corner, kBadge), 5000);
}

TEST(CalibrationScreenTest, CameraPreviewIsMirrored) {
  CalibrationScreen screen(1200, 700);
  CalibrationScreenState s = Session(0.1, 0);
  s.camera = cv::Mat(240, 320, CV_8UC1, cv::Scalar(0));
  s.camera(cv::Rect(0, 0, 160, 240)).setTo(255);  // the image's left half white
  s.face_found = true;
  const cv::Mat img = screen.Draw(s);
  const cv::Rect p = screen.camera_panel();
  const int y = p.y + p.height / 2;
  EXPECT_EQ(img.at<cv::Vec3b>(y, p.x + p.width / 4), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(img.at<cv::Vec3b>(y, p.x + 3 * p.width / 4), cv::Vec3b(255, 255, 255));
}

TEST(CalibrationScreenTest, LostFaceIsFlaggedInRedOverThePreview) {
  CalibrationScreen screen(1200, 700);
  CalibrationScreenState s = Session(0.3, 1);
  s.camera = cv::Mat(240, 320, CV_8UC1, cv::Scalar(255));
  s.face_found = false;
  const cv::Mat img = screen.Draw(s);
  const cv::Rect p = screen.camera_panel();
  const cv::Vec3b band = img.at<cv::Vec3b>(p.y + p.height - 4, p.x + p.width / 2 - 250);
  EXPECT_GT(band[0], 180);  // red
  EXPECT_LT(band[2], 120);
  s.face_found = true;
  EXPECT_EQ(screen.Draw(s).at<cv::Vec3b>(p.y + p.height - 4, p.x + p.width / 2 - 250),
            cv::Vec3b(255, 255, 255));
}

TEST(TargetTextTest, TitlesAndPrompts) {
  EXPECT_EQ(TargetTitle("jaw_open"), "Jaw open");
  EXPECT_EQ(TargetPrompt("smile"), "Smile broadly");
  EXPECT_EQ(TargetPrompt("my_own_face"), "Copy the face on the right");
}

}  // namespace
}  // namespace mimic
