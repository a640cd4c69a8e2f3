#include "common/base/clock.h"

#include <gtest/gtest.h>

namespace mimic {
namespace {

TEST(ClockTest, SteadyClockNeverGoesBackwards) {
  const Clock& clock = SteadyClock::Get();
  Micros last = clock.NowMicros();
  for (int i = 0; i < 10000; ++i) {
    const Micros now = clock.NowMicros();
    ASSERT_GE(now, last);
    last = now;
  }
}

TEST(ClockTest, ManualClockMovesOnlyWhenTold) {
  ManualClock clock(1000);
  EXPECT_EQ(clock.NowMicros(), 1000);
  clock.Advance(33333);
  EXPECT_EQ(clock.NowMicros(), 34333);
  clock.Set(5);
  EXPECT_EQ(clock.NowMicros(), 5);
}

}  // namespace
}  // namespace mimic
