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

// A calibration kept as face crops (the taught one's) must score its frames
// as the whole frames do: re-scoring, the taught views and the online
// learner read each region on the crop at the shifted transform.
TEST(CalibratorTest, CroppedFramesScoreAsWholeFrames) {
  auto actor = MakeActor([](int64_t) { return Neutral(); }, 1);
  ASSERT_NE(actor, nullptr);
  CalibratorOptions whole_options, crop_options;
  crop_options.crop_frames = true;
  auto whole = Calibrator::Create(whole_options);
  auto cropped = Calibrator::Create(crop_options);
  ASSERT_TRUE(whole.ok() && cropped.ok());
  constexpr int kFrames = 12;
  for (int i = 0; i < kFrames; ++i) {
    ActorState s = Neutral();
    s.noise_sigma = 2.0f;
    s.smile = i % 4 == 1 ? 1.0f : 0.0f;
    s.surprise = i % 4 == 3 ? 1.0f : 0.0f;
    s.pose.tx += 0.5f * i;
    const Frame f = actor->Render(s, i);
    ASSERT_TRUE((*whole)->AddFrame(f, -1, true).ok());
    ASSERT_TRUE((*cropped)->AddFrame(f, -1, true).ok());
  }
  ASSERT_EQ((*cropped)->kept().size(), (*whole)->kept().size());
  ASSERT_FALSE((*cropped)->kept().empty());
  for (size_t i = 0; i < (*cropped)->kept().size(); ++i) {
    const CalibrationFrame& c = (*cropped)->kept()[i];
    ASSERT_TRUE(c.crop_origin.has_value());
    EXPECT_FALSE((*whole)->kept()[i].crop_origin.has_value());
    EXPECT_LT(c.frame.grey.total(), (*whole)->kept()[i].frame.grey.total());
  }
  constexpr float kTolerance = 1e-4f;
  const std::vector<LabelledScores> a = (*whole)->Rescore();
  const std::vector<LabelledScores> b = (*cropped)->Rescore();
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    for (int r = 0; r < kNumFaceRegions; ++r) {
      ASSERT_EQ(a[i].x[r].size(), b[i].x[r].size()) << "frame " << i << " region " << r;
      ASSERT_GT(a[i].x[r].size(), 0);
      EXPECT_LT((a[i].x[r] - b[i].x[r]).cwiseAbs().maxCoeff(), kTolerance)
          << "frame " << i << " region " << r;
    }
  }
  EXPECT_EQ((*cropped)->FinishUserDriven().status().code(), StatusCode::kInvalidArgument);
}

// The still actor's frame moved by (dx, dy) whole pixels, flat noise where
// nothing of it lands.
Frame Shifted(const Frame& still, int dx, int dy, cv::RNG& rng) {
  Frame f = NoiseFrame(still.index, rng);
  const int w = still.grey.cols, h = still.grey.rows;
  const cv::Rect from(std::max(0, -dx), std::max(0, -dy), w - std::abs(dx), h - std::abs(dy));
  if (from.width > 0 && from.height > 0) {
    still.grey(from).copyTo(f.grey(from + cv::Point(dx, dy)));
  }
  return f;
}

struct Leaving {
  const char* name;
  int dx, dy;  // pixels a frame
};

class FaceLeavingTest : public ::testing::TestWithParam<Leaving> {};

// The face slides out of the picture and stays out. While its window
// reaches past the edge the tracker matches what is left of it; none of
// those frames may become a calibration frame or cut a view (the full face
// used to gather views of half a face and the background, shrinking its
// window to fit, one lattice step a frame when it leaves slowly), and the
// face is lost soon after.
TEST_P(FaceLeavingTest, CutsNoViewsAndIsNotKept) {
  const Leaving leaving = GetParam();
  auto actor = MakeActor([](int64_t) { return Neutral(); }, 1);
  ASSERT_NE(actor, nullptr);
  auto created = Calibrator::Create(CalibratorOptions{});
  ASSERT_TRUE(created.ok()) << created.status().ToString();
  Calibrator& calibrator = **created;
  constexpr int kStill = 10, kSteps = 80;
  cv::RNG rng(4);
  int last_found = -1, first_outside = -1;
  const cv::Size image(320, 240);
  for (int i = 0; i < kStill + kSteps; ++i) {
    ActorState s = Neutral();
    s.noise_sigma = 2.0f;
    const int k = std::max(0, i - kStill);
    const Frame f = Shifted(actor->Render(s, i), leaving.dx * k, leaving.dy * k, rng);
    ASSERT_TRUE(calibrator.AddFrame(f, -1, true).ok());
    if (calibrator.last_state().face_found) last_found = i;
    if (first_outside < 0 && calibrator.tracker().initialized()) {
      RegionTransform truth{testing::kCentreX + leaving.dx * k, testing::kCentreY + leaving.dy * k,
                            1.0f, 0.0f};
      if (!WindowInImage(truth, calibrator.tracker().face_window(), image)) first_outside = i;
    }
  }
  ASSERT_TRUE(calibrator.tracker().initialized());
  ASSERT_GT(first_outside, kStill);
  for (const CalibrationFrame& k : calibrator.kept()) {
    EXPECT_LE(k.frame.index, first_outside + 1) << "kept with the face partly out of the picture";
  }
  EXPECT_GE(static_cast<int>(calibrator.kept().size()), first_outside - 3);
  EXPECT_EQ(calibrator.tracker().network(FaceRegion::kFace).num_views(), 1);
  for (int r = 1; r < kNumFaceRegions; ++r) {
    EXPECT_EQ(calibrator.tracker().network(static_cast<FaceRegion>(r)).num_views(), 1)
        << FaceRegionName(static_cast<FaceRegion>(r));
  }
  EXPECT_LT(last_found, first_outside + 12) << "the face is still 'found' long after it left";
}

INSTANTIATE_TEST_SUITE_P(Directions, FaceLeavingTest,
                         ::testing::Values(Leaving{"LeftFast", -8, 0},
                                           Leaving{"UpRightSlow", 3, -2}),
                         [](const ::testing::TestParamInfo<Leaving>& p) { return p.param.name; });

}  // namespace
}  // namespace mimic
