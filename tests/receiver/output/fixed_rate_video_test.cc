#include "receiver/output/fixed_rate_video.h"

#include <gtest/gtest.h>

namespace mimic {
namespace {

constexpr Micros kPeriod = 40'000;  // 25 fps

TEST(FrameSlotsTest, OnTimeRendersFillOneSlotEach) {
  FrameSlots slots(kPeriod);
  EXPECT_EQ(slots.Hold(1'000'000), 0);
  for (int k = 1; k <= 10; ++k) EXPECT_EQ(slots.Hold(1'000'000 + k * kPeriod), 1) << k;
  EXPECT_EQ(slots.Finish(), 1);
  EXPECT_EQ(slots.slots_emitted(), 11);
}

TEST(FrameSlotsTest, ALateRenderRepeatsTheFrameBeforeForTheSlotsItMissed) {
  FrameSlots slots(kPeriod);
  slots.Hold(0);
  EXPECT_EQ(slots.Hold(kPeriod), 1);
  // Rendering stalled for three periods: the frame held since slot 1 also
  // stands for slots 2 and 3.
  EXPECT_EQ(slots.Hold(4 * kPeriod), 3);
  EXPECT_EQ(slots.Finish(), 1);
  EXPECT_EQ(slots.slots_emitted(), 5) << "slots 0..4: the video lasts as long as time passed";
}

TEST(FrameSlotsTest, DurationFollowsTheClockNotTheRenderCount) {
  // Renders at a third of the rate for 30 s still make a 30 s video.
  FrameSlots slots(kPeriod);
  int64_t renders = 0;
  for (Micros t = 0; t <= 30'000'000; t += 3 * kPeriod, ++renders) slots.Hold(t);
  slots.Finish();
  EXPECT_EQ(renders, 251);
  EXPECT_EQ(slots.slots_emitted(), 30'000'000 / kPeriod + 1);
}

TEST(FrameSlotsTest, TwoRendersInOneSlotKeepTheLatest) {
  FrameSlots slots(kPeriod);
  slots.Hold(0);
  EXPECT_EQ(slots.Hold(kPeriod), 1);
  EXPECT_EQ(slots.Hold(kPeriod + kPeriod / 4), 0) << "replaces the held frame";
  EXPECT_EQ(slots.Hold(2 * kPeriod), 1);
  EXPECT_EQ(slots.Finish(), 1);
  EXPECT_EQ(slots.slots_emitted(), 3);
}

TEST(FrameSlotsTest, TimerJitterAroundATickStaysInThatTicksSlot) {
  FrameSlots slots(kPeriod);
  slots.Hold(0);
  EXPECT_EQ(slots.Hold(kPeriod - 3'000), 1);
  EXPECT_EQ(slots.Hold(2 * kPeriod + 5'000), 1);
  EXPECT_EQ(slots.Hold(3 * kPeriod - 1'000), 1);
}

TEST(FrameSlotsTest, NothingHeldFillsNothing) {
  FrameSlots slots(kPeriod);
  EXPECT_EQ(slots.Finish(), 0);
  EXPECT_EQ(slots.slots_emitted(), 0);
}

}  // namespace
}  // namespace mimic
