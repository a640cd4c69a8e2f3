// Calibrator::AddFrame on inputs where the face is not always there: frames
// before the first face, frames after it has gone. The face is the still
// actor (Grace Hopper's portrait, no GL); "no face" frames are flat noise.
#include "sender/calib/calibrator.h"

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

}  // namespace
}  // namespace mimic
