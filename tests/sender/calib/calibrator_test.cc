// Calibrator::AddFrame on inputs where the face is not always there: frames
// before the first face, frames after it has gone. The face is the still
// actor (Grace Hopper's portrait, no GL); "no face" frames are flat noise.
#include "sender/calib/calibrator.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "tests/sender/track/still_actor.h"

namespace mimic {
namespace {

using testing::MakeActor;
using testing::Neutral;

Frame NoiseFrame(int64_t index, cv::RNG& rng) {
  Frame f;
  f.grey = cv::Mat(240, 320, CV_8UC1);
  rng.fill(f.grey, cv::RNG::UNIFORM, 90, 110);
  f.index = index;
  f.capture_time = index * 33'333;
  return f;
}

// A clip that opens on frames without a face used to crash here (the
// tracker has no networks before the first face is found).
TEST(CalibratorTest, FramesBeforeTheFirstFaceAreCountedAndNotKept) {
  auto actor = MakeActor([](int64_t) { return Neutral(); }, 1);
  ASSERT_NE(actor, nullptr);
  auto created = Calibrator::Create(CalibratorOptions{});
  ASSERT_TRUE(created.ok()) << created.status().ToString();
  Calibrator& calibrator = **created;
  cv::RNG rng(3);
  constexpr int kEmpty = 12, kFace = 8;
  int64_t index = 0;
  for (int i = 0; i < kEmpty; ++i) {
    ASSERT_TRUE(calibrator.AddFrame(NoiseFrame(index++, rng), -1, true).ok());
  }
  EXPECT_FALSE(calibrator.tracker().initialized());
  EXPECT_EQ(calibrator.frames_lost(), kEmpty);
  EXPECT_TRUE(calibrator.kept().empty());
  for (int i = 0; i < kFace; ++i) {
    ActorState s = Neutral();
    s.noise_sigma = 2.0f;
    Frame f = actor->Render(s, index);
    f.capture_time = index++ * 33'333;
    ASSERT_TRUE(calibrator.AddFrame(f, -1, true).ok());
  }
  EXPECT_EQ(calibrator.frames_seen(), kEmpty + kFace);
  EXPECT_EQ(calibrator.frames_lost(), kEmpty);
  ASSERT_EQ(calibrator.kept().size(), static_cast<size_t>(kFace));
  EXPECT_EQ(calibrator.kept().front().frame.index, kEmpty);
  EXPECT_EQ(calibrator.kept().front().view_count[0], 1);
}

// The face slides out of the picture to the left and stays out (the
// picture moves, and flat noise comes in from the right). While its window
// reaches past the edge the tracker matches what is left of it; none of
// those frames may become a calibration frame or cut a view (the full face
// used to gather views of half a face and the background, shrinking its
// window to fit), and the face is lost soon after.
TEST(CalibratorTest, FaceLeavingThePictureCutsNoViewsAndIsNotKept) {
  auto actor = MakeActor([](int64_t) { return Neutral(); }, 1);
  ASSERT_NE(actor, nullptr);
  auto created = Calibrator::Create(CalibratorOptions{});
  ASSERT_TRUE(created.ok()) << created.status().ToString();
  Calibrator& calibrator = **created;
  constexpr int kStepPx = 8;  // per frame
  constexpr int kStill = 10, kSteps = 40;  // then from the centre to well past the left edge
  cv::RNG rng(4);
  int64_t index = 0;
  int last_found = -1;
  for (int i = 0; i < kStill + kSteps; ++i) {
    ActorState s = Neutral();
    s.noise_sigma = 2.0f;
    const Frame still = actor->Render(s, index);
    Frame f = NoiseFrame(index++, rng);
    const int shift = kStepPx * std::max(0, i - kStill);
    if (shift < f.grey.cols) {
      still.grey.colRange(shift, still.grey.cols).copyTo(f.grey.colRange(0, f.grey.cols - shift));
    }
    ASSERT_TRUE(calibrator.AddFrame(f, -1, true).ok());
    if (calibrator.last_state().face_found) last_found = i;
  }
  ASSERT_TRUE(calibrator.tracker().initialized());
  const cv::Size window = calibrator.tracker().face_window();
  for (const CalibrationFrame& k : calibrator.kept()) {
    EXPECT_TRUE(WindowInImage(k.state.face, window, k.frame.grey.size()))
        << "frame " << k.frame.index << " kept with the face at x = " << k.state.face.tx;
  }
  // The window's left edge reaches x = 0 once the centre is under half a
  // window from it: the face is leaving from that frame on.
  const int at_edge =
      kStill + static_cast<int>(std::ceil((testing::kCentreX - 0.5f * (window.width - 1)) /
                                          kStepPx));
  EXPECT_LE(static_cast<int>(calibrator.kept().size()), at_edge);
  EXPECT_GE(static_cast<int>(calibrator.kept().size()), at_edge - 2);
  EXPECT_EQ(calibrator.tracker().network(FaceRegion::kFace).num_views(), 1);
  EXPECT_LT(last_found, at_edge + 10) << "the face is still 'found' long after it left";
}

}  // namespace
}  // namespace mimic
