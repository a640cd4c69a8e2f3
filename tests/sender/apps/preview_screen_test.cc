// PreviewScreen, the picture of mimic-send's --preview window: the frame in
// its own colours beside a panel, the face box where the tracker put it, a
// bar per view in each region's colour, the link's state in the strip, and
// a "face lost" card when there is no face.
#include "sender/apps/preview_screen.h"
#include "sender/apps/preview_window.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mimic {
namespace {

std::unique_ptr<PreviewScreen> Screen() {
  auto s = PreviewScreen::Create(480);
  EXPECT_TRUE(s.ok()) << s.status().message();
  return s.ok() ? std::move(*s) : nullptr;
}

bool Near(Rgb a, Rgb b, int tol = 40) {
  return std::abs(a.r - b.r) <= tol && std::abs(a.g - b.g) <= tol && std::abs(a.b - b.b) <= tol;
}

int CountNear(const RgbImage& img, int x0, int y0, int x1, int y1, Rgb c, int tol = 40) {
  int n = 0;
  for (int y = std::max(0, y0); y < std::min(img.height, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(img.width, x1); ++x) n += Near(img.at(x, y), c, tol);
  return n;
}

// A face found at (180, 140) of a 360x288 frame, 3 views a region.
PerceptualState Found() {
  PerceptualState s;
  s.face_found = true;
  s.confidence = 0.9f;
  for (int r = 0; r < kNumFaceRegions; ++r) {
    s.x[r].resize(3);
    s.x[r] << 0.3f, 0.9f, 0.5f;
    s.regions[r].best_view = 1;
    s.regions[r].best_score = 0.9f;
    s.regions[r].transform.tx = 180;
    s.regions[r].transform.ty = 140;
    s.regions[r].transform.scale = 1;
  }
  s.face = s.regions[0].transform;
  return s;
}

RegionWindows Windows() {
  RegionWindows w;
  w.fill({40, 20});
  w[0] = {120, 150};
  return w;
}

TEST(PreviewScreenTest, FrameScaledBesidePanelAndStrip) {
  auto screen = Screen();
  ASSERT_TRUE(screen);
  const cv::Mat grey(288, 360, CV_8UC1, cv::Scalar(128));
  const RgbImage img = screen->Draw(grey, Found(), Windows(), MotorVector::Zero(), {});
  EXPECT_EQ(img.width, 600 + PreviewScreen::kPanelWidth);  // 360x288 scaled to 480 high
  EXPECT_EQ(img.height, 480 + PreviewScreen::kStripHeight);
  EXPECT_EQ(screen->ScreenSize({360, 288}), cv::Size(img.width, img.height));
  EXPECT_EQ(img.at(10, 10), (Rgb{128, 128, 128}));  // the frame, away from the boxes
}

TEST(PreviewScreenTest, AColourFrameKeepsItsColours) {
  auto screen = Screen();
  ASSERT_TRUE(screen);
  const cv::Mat bgr(288, 360, CV_8UC3, cv::Scalar(30, 60, 200));  // BGR: a red picture
  const RgbImage img = screen->Draw(bgr, Found(), Windows(), MotorVector::Zero(), {});
  EXPECT_EQ(img.at(10, 10), (Rgb{200, 60, 30}));
}

TEST(PreviewScreenTest, TheFaceBoxIsDrawnWhereTheTrackerPutIt) {
  auto screen = Screen();
  ASSERT_TRUE(screen);
  const cv::Mat grey(288, 360, CV_8UC1, cv::Scalar(0));
  const RgbImage img = screen->Draw(grey, Found(), Windows(), MotorVector::Zero(), {});
  const Rgb face = PreviewScreen::RegionColour(FaceRegion::kFace);
  // The face window 120x150 at (180, 140), scaled by 480/288: corners near
  // (200, 108) and (400, 358) on screen.
  const double k = 480.0 / 288;
  const int x0 = static_cast<int>((180 - 60) * k), y0 = static_cast<int>((140 - 75) * k);
  const int x1 = static_cast<int>((180 + 60) * k), y1 = static_cast<int>((140 + 75) * k);
  EXPECT_GT(CountNear(img, x0 - 4, y0 - 4, x0 + 20, y0 + 20, face), 10);
  EXPECT_GT(CountNear(img, x1 - 20, y1 - 20, x1 + 4, y1 + 4, face), 10);
  EXPECT_EQ(CountNear(img, 0, 0, x0 - 10, y0 - 10, face), 0);
  // Lost: no box, a card with a red dot over the frame.
  PerceptualState lost = Found();
  lost.face_found = false;
  const RgbImage gone = screen->Draw(grey, lost, Windows(), MotorVector::Zero(), {});
  EXPECT_EQ(CountNear(gone, x0 - 4, y0 - 4, x0 + 20, y0 + 20, face), 0);
  EXPECT_GT(CountNear(gone, 0, 300, 600, 480, {232, 72, 72}), 20);
}

TEST(PreviewScreenTest, ThePanelShowsEveryRegionsScoresInItsColour) {
  auto screen = Screen();
  ASSERT_TRUE(screen);
  const cv::Mat grey(288, 360, CV_8UC1, cv::Scalar(0));
  const RgbImage img = screen->Draw(grey, Found(), Windows(), MotorVector::Zero(), {});
  for (FaceRegion r :
       {FaceRegion::kFace, FaceRegion::kLeftEye, FaceRegion::kLeftBrow, FaceRegion::kMouth}) {
    EXPECT_GT(CountNear(img, 600, 0, img.width, 480, PreviewScreen::RegionColour(r)), 30)
        << FaceRegionName(r);
  }
  // Higher scores draw longer bars: all scores 0 leaves less colour.
  PerceptualState low = Found();
  for (auto& x : low.x) x.setZero();
  const RgbImage empty = screen->Draw(grey, low, Windows(), MotorVector::Zero(), {});
  const Rgb mouth = PreviewScreen::RegionColour(FaceRegion::kMouth);
  EXPECT_LT(CountNear(empty, 600, 0, img.width, 480, mouth),
            CountNear(img, 600, 0, img.width, 480, mouth));
}

TEST(PreviewScreenTest, TheStripSaysTheLinksState) {
  auto screen = Screen();
  ASSERT_TRUE(screen);
  const cv::Mat grey(288, 360, CV_8UC1, cv::Scalar(0));
  for (auto link : {PreviewLinkState::kConnecting, PreviewLinkState::kConnected,
                    PreviewLinkState::kReconnecting, PreviewLinkState::kKeyMismatch}) {
    PreviewStatus s{.name = "alice", .link = link, .peer = "127.0.0.1:5004"};
    const RgbImage img = screen->Draw(grey, Found(), Windows(), MotorVector::Zero(), s);
    EXPECT_GT(CountNear(img, 0, 480, 40, img.height, PreviewScreen::LinkColour(link), 10), 30);
  }
  EXPECT_EQ(
      PreviewScreen::LinkText({.link = PreviewLinkState::kConnected, .peer = "10.0.0.2:5004"}),
      "connected to 10.0.0.2:5004");
  EXPECT_NE(PreviewScreen::LinkText({.link = PreviewLinkState::kKeyMismatch, .peer = "x"})
                .find("passphrases differ"),
            std::string::npos);
  EXPECT_EQ(
      PreviewScreen::LinkText({.link = PreviewLinkState::kReconnecting, .peer = "10.0.0.2:5004"}),
      "peer lost: reconnecting to 10.0.0.2:5004\xe2\x80\xa6");
}

TEST(PreviewScreenTest, TheLinksStateComesFromItsSnapshot) {
  SenderLink::Snapshot snap;
  snap.state = SenderSession::State::kHelloSent;
  EXPECT_EQ(PreviewWindow::LinkStatus(snap, false).link, PreviewLinkState::kConnecting);
  // Hellos again after a session was open: the receiver went away.
  EXPECT_EQ(PreviewWindow::LinkStatus(snap, true).link, PreviewLinkState::kReconnecting);
  snap.state = SenderSession::State::kOpen;
  EXPECT_EQ(PreviewWindow::LinkStatus(snap, true).link, PreviewLinkState::kConnected);
  snap.state = SenderSession::State::kHelloSent;
  snap.key_mismatch = "the passphrases differ";
  EXPECT_EQ(PreviewWindow::LinkStatus(snap, false).link, PreviewLinkState::kKeyMismatch);
}

TEST(PreviewScreenTest, CalibrationShowsItsProgressAndWhatItWaitsFor) {
  auto screen = Screen();
  ASSERT_TRUE(screen);
  const cv::Mat grey(288, 360, CV_8UC1, cv::Scalar(0));
  const Rgb bar{86, 168, 255}, amber{242, 182, 60};
  auto filled = [&](double kept_s, const std::string& note) {
    const RgbImage img = screen->DrawCalibrating(grey, Found(), Windows(), kept_s, 12, note, {});
    EXPECT_EQ(img.width, 600 + PreviewScreen::kPanelWidth);
    return std::pair{CountNear(img, 0, 360, 600, 480, bar, 10),
                     CountNear(img, 0, 360, 600, 480, amber, 10)};
  };
  const auto none = filled(0, ""), half = filled(6, ""), full = filled(12, "");
  EXPECT_LT(none.first, half.first);  // the bar grows with the seconds kept
  EXPECT_LT(half.first, full.first);
  EXPECT_GT(full.first, 2 * (half.first - none.first));
  EXPECT_EQ(half.second, 0);
  // Waiting for a face: the dot turns amber.
  EXPECT_GT(filled(3, "waiting for a face\xe2\x80\xa6").second, 50);
}

TEST(PreviewScreenTest, ABadHeightIsRefused) {
  EXPECT_EQ(PreviewScreen::Create(10).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace mimic
