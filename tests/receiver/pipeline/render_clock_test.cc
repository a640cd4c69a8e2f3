#include "receiver/pipeline/render_clock.h"

#include <gtest/gtest.h>

namespace mimic {
namespace {

constexpr Micros kStart = 5'000'000;
constexpr double kFps = 25;
constexpr Micros kPeriod = 40'000;

TEST(RenderClockTest, FixedRateRendersOnTicksAndStepsOnePeriodEach) {
  RenderClock clock(RenderClock::Mode::kFixedRate, kStart, kFps);
  EXPECT_EQ(clock.NotBefore(), kStart);
  EXPECT_FALSE(clock.DataDeadline());
  for (int k = 0; k < 5; ++k) {
    const Micros now = kStart + k * kPeriod + 700;  // a little late, as timers are
    ASSERT_GE(now, clock.NotBefore());
    const RenderClock::Tick t = clock.Begin(now);
    EXPECT_EQ(t.slot_us, kStart + k * kPeriod);
    EXPECT_DOUBLE_EQ(t.step_s, 1 / kFps);
    EXPECT_EQ(clock.NotBefore(), kStart + (k + 1) * kPeriod);
  }
}

TEST(RenderClockTest, ALateRenderSkipsThePassedTicksAndThePhysicsKeepsRealTime) {
  RenderClock clock(RenderClock::Mode::kFixedRate, kStart, kFps);
  clock.Begin(kStart);
  // The render due at tick 1 starts 2.5 periods late: it stands for tick
  // 3, the latest that has come; ticks 1 and 2 are skipped.
  RenderClock::Tick t = clock.Begin(kStart + 3 * kPeriod + kPeriod / 2);
  EXPECT_EQ(t.slot_us, kStart + 3 * kPeriod);
  EXPECT_DOUBLE_EQ(t.step_s, 3 / kFps) << "three periods passed since tick 0";
  EXPECT_EQ(clock.NotBefore(), kStart + 4 * kPeriod);
  t = clock.Begin(kStart + 4 * kPeriod);
  EXPECT_EQ(t.slot_us, kStart + 4 * kPeriod);
  EXPECT_DOUBLE_EQ(t.step_s, 1 / kFps);
}

// A physics slower than real time must not make each render catch up on
// a longer stretch than the last (the loop would stall): past the bound
// the face's motion slows instead.
TEST(RenderClockTest, AVeryLateRenderStepsThePhysicsAtMostTheCatchUpBound) {
  RenderClock clock(RenderClock::Mode::kFixedRate, kStart, kFps);
  clock.Begin(kStart);
  const RenderClock::Tick t = clock.Begin(kStart + 30 * kPeriod);
  EXPECT_EQ(t.slot_us, kStart + 30 * kPeriod) << "the slot still keeps real time";
  EXPECT_DOUBLE_EQ(t.step_s, RenderClock::kMaxCatchUpS);
  EXPECT_LT(RenderClock::kMaxCatchUpS, 30 / kFps);
}

TEST(RenderClockTest, OnArrivalRendersAtMostFourAPeriodAndWaitsAtMostTwo) {
  RenderClock clock(RenderClock::Mode::kOnArrival, kStart, kFps);
  EXPECT_FALSE(clock.DataDeadline()) << "the first render waits for nothing";
  RenderClock::Tick t = clock.Begin(kStart + 1'000);
  EXPECT_EQ(t.slot_us, kStart + 1'000);
  EXPECT_DOUBLE_EQ(t.step_s, 1 / kFps);
  EXPECT_EQ(clock.NotBefore(), kStart + 1'000 + kPeriod / 4);
  ASSERT_TRUE(clock.DataDeadline());
  EXPECT_EQ(*clock.DataDeadline(), kStart + 1'000 + 2 * kPeriod);
  // An arrival 15 ms later: the physics steps the 15 ms that passed.
  t = clock.Begin(kStart + 16'000);
  EXPECT_NEAR(t.step_s, 0.015, 1e-9);
  // After a long silence the step is capped at two periods.
  t = clock.Begin(kStart + 2'000'000);
  EXPECT_DOUBLE_EQ(t.step_s, 2 / kFps);
  EXPECT_EQ(clock.renders(), 3);
}

}  // namespace
}  // namespace mimic
