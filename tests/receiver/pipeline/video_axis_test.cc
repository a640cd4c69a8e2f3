#include "receiver/pipeline/video_axis.h"

#include <gtest/gtest.h>

namespace mimic {
namespace {

constexpr Micros kPeriod = 33'333;

TEST(VideoAxisTest, BeforeTheStreamFirstPlaysTheVideoHasNotBegun) {
  VideoAxis axis;
  EXPECT_FALSE(axis.Place(PlayoutState::kIdle, 0, 0).has_value());
  EXPECT_FALSE(axis.Place(PlayoutState::kHolding, 0, kPeriod).has_value());
  EXPECT_EQ(axis.Place(PlayoutState::kPlaying, 7'000'000, 2 * kPeriod), 7'000'000);
}

// A playout delay that shrinks shows the stream faster than the render
// clock runs: the file follows what was shown, not when.
TEST(VideoAxisTest, WhileTheStreamPlaysThePlaceIsTheInstantShownNotTheRenderTime) {
  VideoAxis axis;
  for (int k = 0; k < 30; ++k) {
    const Micros cursor = 1'000'000 + 2 * k * kPeriod;  // twice real time
    EXPECT_EQ(axis.Place(PlayoutState::kPlaying, cursor, 50'000'000 + k * kPeriod), cursor)
        << "render " << k;
  }
}

TEST(VideoAxisTest, AnEarlierInstantShownStaysInThePlaceBefore) {
  VideoAxis axis;
  axis.Place(PlayoutState::kPlaying, 1'000'000, 0);
  EXPECT_EQ(axis.Place(PlayoutState::kPlaying, 990'000, kPeriod), 1'000'000);
  EXPECT_EQ(axis.Place(PlayoutState::kPlaying, 1'100'000, 2 * kPeriod), 1'100'000);
}

// A freeze (holding, easing) goes on with the render clock, so its slots
// hold the frozen face; when the stream plays again the cursor takes over.
TEST(VideoAxisTest, AFreezeFillsItsTimeWithTheHeldFace) {
  VideoAxis axis;
  axis.Place(PlayoutState::kPlaying, 1'000'000, 0);
  EXPECT_EQ(axis.Place(PlayoutState::kHolding, 1'000'000, 500'000), 1'500'000);
  EXPECT_EQ(axis.Place(PlayoutState::kEasing, 1'000'000, 800'000), 1'800'000);
  // The stream resumes 1 s after the freeze began, as its capture times say.
  EXPECT_EQ(axis.Place(PlayoutState::kPlaying, 2'000'000, 1'000'000), 2'000'000);
}

// Another session (a sender restarted, its clock from zero) does not send
// the file back to its start nor leave it waiting for the old clock.
TEST(VideoAxisTest, ACursorFromAnotherClockGoesOnFromWhereTheFileWas) {
  VideoAxis axis;
  axis.Place(PlayoutState::kPlaying, 90'000'000, 0);
  EXPECT_EQ(axis.Place(PlayoutState::kPlaying, 5'000, kPeriod), 90'000'000 + kPeriod);
  EXPECT_EQ(axis.Place(PlayoutState::kPlaying, 5'000 + kPeriod, 2 * kPeriod),
            90'000'000 + 2 * kPeriod);
  // And a clock far ahead of the render clock alike.
  EXPECT_EQ(axis.Place(PlayoutState::kPlaying, 900'000'000, 3 * kPeriod),
            90'000'000 + 3 * kPeriod);
}

}  // namespace
}  // namespace mimic
