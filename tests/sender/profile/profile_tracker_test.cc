// A tracker rebuilt from a saved profile behaves as the tracker the profile
// was calibrated with: calibrate model-driven on the rendered face-model
// actor, MakeProfile → SaveProfile → LoadProfile → TrackerFromProfile, then
// run the same test frames through both trackers (and the calibrated vs the
// loaded mapper). Profiles whose views and windows disagree are refused.
#include <cmath>
#include <cstdio>
#include <string>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>

#include "sender/profile/profile_io.h"
#include "sender/profile/profile_tracker.h"
#include "tests/sender/calib/actor_clips.h"

namespace mimic {
namespace {

// The profile stores each view's template (float grey levels) and its cut
// anchor, so the restored tracker should match exactly; the tolerances
// leave room for float round-off only (measured: 0 on every frame).
constexpr float kMaxXDifference = 0.03f;
constexpr float kMaxYDifference = 0.03f;
constexpr int kTestFrames = 240;

class ProfileTrackerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const ModelDrivenSession session = testing::Session();
    auto calib = testing::MakeSyntheticActor(
        [&](int64_t i) { return testing::CalibrationFrame(session, i); },
        static_cast<int64_t>(session.duration_s() * testing::kFps), 11);
    ASSERT_NE(calib, nullptr);
    auto first = calib->Render(testing::CalibrationFrame(session, 0));
    ASSERT_TRUE(first.ok() && first->truth);
    options_ = new CalibratorOptions;
    options_->tracker.roi = testing::RoiAround(first->truth->pose.tx, first->truth->pose.ty);
    auto run = testing::CalibrateModelDriven(*calib, session, *options_);
    ASSERT_TRUE(run.ok()) << run.status().ToString();
    run_ = new testing::CalibrationRun(std::move(*run));
    auto test = testing::MakeSyntheticActor(testing::TestFrame, kTestFrames, 99);
    ASSERT_NE(test, nullptr);
    frames_ = new std::vector<Frame>;
    while (!test->AtEnd()) {
      auto f = test->Next();
      ASSERT_TRUE(f.ok()) << f.status().ToString();
      f->grey = f->grey.clone();
      frames_->push_back(std::move(*f));
    }
  }
  static void TearDownTestSuite() {
    delete run_;
    delete frames_;
    delete options_;
  }
  void SetUp() override {
    if (run_ == nullptr || frames_ == nullptr) GTEST_SKIP() << "calibration failed";
  }

  static std::string TempPath(const char* name) {
    return ::testing::TempDir() + "/profile_tracker_" + std::to_string(getpid()) + "_" + name;
  }

  static inline CalibratorOptions* options_ = nullptr;
  static inline testing::CalibrationRun* run_ = nullptr;
  static inline std::vector<Frame>* frames_ = nullptr;
};

TEST_F(ProfileTrackerTest, RestoredTrackerReproducesScoresAndActivations) {
  const std::string path = TempPath("roundtrip.mimicprof");
  ASSERT_TRUE(SaveProfile(run_->result.profile, path).ok());
  auto loaded = LoadProfile(path);
  std::remove(path.c_str());
  ASSERT_TRUE(loaded.ok()) << loaded.status().ToString();
  auto restored = TrackerFromProfile(*loaded, options_->tracker);
  ASSERT_TRUE(restored.ok()) << restored.status().ToString();
  auto mapper = MapperFromProfile(*loaded);
  ASSERT_TRUE(mapper.ok()) << mapper.status().ToString();

  Tracker& original = run_->calibrator->tracker();
  original.set_learning(false);
  ASSERT_EQ((*restored)->num_regions(), original.num_regions());
  for (int r = 0; r < original.num_regions(); ++r) {
    EXPECT_EQ((*restored)->network(static_cast<FaceRegion>(r)).num_views(),
              original.network(static_cast<FaceRegion>(r)).num_views());
  }
  EXPECT_EQ((*restored)->face_window(), original.face_window());

  MotorVector y_original = NeutralMotorVector(), y_restored = NeutralMotorVector();
  float max_dx = 0, max_dy = 0, sum_dy = 0;
  int compared = 0, found_original = 0, found_restored = 0;
  for (const Frame& frame : *frames_) {
    auto a = original.Process(frame);
    auto b = (*restored)->Process(frame);
    ASSERT_TRUE(a.ok() && b.ok());
    found_original += a->face_found;
    found_restored += b->face_found;
    const Status sa = run_->result.mapper.Map(*a, &y_original);
    const Status sb = mapper->Map(*b, &y_restored);
    ASSERT_TRUE(sa.ok() || sa.code() == StatusCode::kUnavailable) << sa.ToString();
    ASSERT_TRUE(sb.ok() || sb.code() == StatusCode::kUnavailable) << sb.ToString();
    if (!a->face_found || !b->face_found) continue;
    ++compared;
    for (int r = 0; r < original.num_regions(); ++r) {
      ASSERT_EQ(a->x[r].size(), b->x[r].size());
      if (a->x[r].size() > 0) max_dx = std::max(max_dx, (a->x[r] - b->x[r]).cwiseAbs().maxCoeff());
    }
    const float dy = (y_original - y_restored).head(kNumMuscles).cwiseAbs().maxCoeff();
    max_dy = std::max(max_dy, dy);
    sum_dy += dy;
  }
  std::printf("%d frames: face found %d (calibrated) / %d (restored); max |dX| %.4f, "
              "max |dY| %.4f, mean max |dY| %.4f\n",
              kTestFrames, found_original, found_restored, max_dx, max_dy,
              compared ? sum_dy / compared : 0.0f);
  EXPECT_EQ(found_restored, kTestFrames);
  EXPECT_EQ(found_original, kTestFrames);
  EXPECT_EQ(compared, kTestFrames);
  EXPECT_LE(max_dx, kMaxXDifference);
  EXPECT_LE(max_dy, kMaxYDifference);
}

TEST_F(ProfileTrackerTest, TruncatedViewIsRefused) {
  profile::Profile p = run_->result.profile;
  ASSERT_GT(p.regions_size(), 0);
  auto* view = p.mutable_regions(0)->mutable_views(0);
  view->mutable_mean()->RemoveLast();
  const auto tracker = TrackerFromProfile(p, options_->tracker);
  ASSERT_FALSE(tracker.ok());
  EXPECT_EQ(tracker.status().code(), StatusCode::kCorrupt) << tracker.status().ToString();
  EXPECT_NE(tracker.status().message().find("mean values"), std::string::npos)
      << tracker.status().ToString();
  // The same file on disk is refused on load.
  EXPECT_FALSE(ParseProfile(SerializeProfile(p)).ok());
}

TEST_F(ProfileTrackerTest, ViewCroppedOutOfItsWindowIsRefused) {
  // A self-consistent view (mean = width × height) that no longer fits its
  // region's window: passes ValidateProfile, refused by the tracker.
  profile::Profile p = run_->result.profile;
  auto* region = p.mutable_regions(p.regions_size() - 1);
  auto* view = region->mutable_views(0);
  const int w = static_cast<int>(view->width()), h = static_cast<int>(view->height());
  profile::View cropped = *view;
  cropped.set_width(w - 2);
  cropped.clear_mean();
  cropped.clear_variance();
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w - 2; ++x) cropped.add_mean(view->mean(y * w + x));
  }
  *view = cropped;
  ASSERT_TRUE(ValidateProfile(p).ok());
  const auto tracker = TrackerFromProfile(p, options_->tracker);
  ASSERT_FALSE(tracker.ok());
  EXPECT_EQ(tracker.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(tracker.status().message().find("does not fit the window"), std::string::npos)
      << tracker.status().ToString();
}

TEST_F(ProfileTrackerTest, ProfileWithoutFaceWidthIsRefused) {
  profile::Profile p = run_->result.profile;
  p.set_face_width_px(0);
  const auto tracker = TrackerFromProfile(p, options_->tracker);
  ASSERT_FALSE(tracker.ok());
  EXPECT_NE(tracker.status().message().find("face_width_px"), std::string::npos)
      << tracker.status().ToString();
}

TEST_F(ProfileTrackerTest, ProfileWithoutFaceRegionIsRefused) {
  profile::Profile p = run_->result.profile;
  auto* regions = p.mutable_regions();
  for (int i = 0; i < regions->size(); ++i) {
    if (regions->Get(i).kind() == profile::REGION_FULL_FACE) {
      regions->DeleteSubrange(i, 1);
      break;
    }
  }
  const auto tracker = TrackerFromProfile(p, options_->tracker);
  ASSERT_FALSE(tracker.ok());
  EXPECT_NE(tracker.status().message().find("no face region"), std::string::npos)
      << tracker.status().ToString();
}

}  // namespace
}  // namespace mimic
