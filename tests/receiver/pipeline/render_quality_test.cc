#include "receiver/pipeline/render_quality.h"

#include <gtest/gtest.h>

namespace mimic {
namespace {

constexpr Micros kPeriod = 33'333;  // 30 fps

// Feeds `n` renders of `render_us`, one a period from `*now`; returns how
// many changed the level.
int Feed(RenderQuality* q, Micros render_us, int n, Micros* now) {
  int changes = 0;
  for (int i = 0; i < n; ++i) {
    *now += kPeriod;
    changes += q->Observe(render_us, kPeriod, *now) ? 1 : 0;
  }
  return changes;
}

TEST(RenderQualityTest, LevelsDropMultisamplingBeforeResolution) {
  RenderQuality q(4);
  ASSERT_EQ(q.levels().size(), 6u);
  EXPECT_EQ(q.levels()[0], (RenderLevel{4, 1.0}));
  EXPECT_EQ(q.levels()[1], (RenderLevel{2, 1.0}));
  EXPECT_EQ(q.levels()[2], (RenderLevel{1, 1.0}));
  EXPECT_EQ(q.levels()[3], (RenderLevel{1, 0.75}));
  EXPECT_EQ(q.levels().back(), (RenderLevel{1, 0.375}));
  EXPECT_EQ(RenderQuality(1).levels().front(), (RenderLevel{1, 1.0}));
}

TEST(RenderQualityTest, ARendererThatKeepsUpStaysAtTheBestLevel) {
  RenderQuality q(4);
  Micros now = 0;
  EXPECT_EQ(Feed(&q, 10'000, 300, &now), 0);  // 30 % of the period
  EXPECT_EQ(q.index(), 0);
}

TEST(RenderQualityTest, FallingBehindStepsDownOneLevelASecondUntilItKeepsUp) {
  RenderQuality q(4);
  Micros now = 0;
  // 40 ms renders against a 33 ms clock: behind.
  Feed(&q, 40'000, RenderQuality::kWindow, &now);
  EXPECT_EQ(q.index(), 1);
  // Not again within the hold, however slow.
  Feed(&q, 40'000, 20, &now);
  EXPECT_EQ(q.index(), 1);
  Feed(&q, 40'000, 30, &now);
  EXPECT_EQ(q.index(), 2);
  EXPECT_EQ(q.steps_down(), 2);
}

TEST(RenderQualityTest, OneSlowRenderDoesNotStepDown) {
  RenderQuality q(4);
  Micros now = 0;
  for (int i = 0; i < 100; ++i) {
    now += kPeriod;
    q.Observe(i % 10 == 0 ? 90'000 : 12'000, kPeriod, now);
  }
  EXPECT_EQ(q.index(), 0);
}

TEST(RenderQualityTest, HeadroomStepsBackUpButNotIntoALevelItCannotKeep) {
  RenderQuality q(1);  // 1.0, 0.75, 0.5, 0.375
  Micros now = 0;
  Feed(&q, 30'000, 60, &now);  // 90 % of the period: down to 3/4, then 1/2
  ASSERT_EQ(q.level(), (RenderLevel{1, 0.5}));
  // 12 ms at 1/2 size predicts 12 × (0.75² / 0.5²) = 27 ms at 3/4: over
  // 55 % of the period, so it stays.
  Feed(&q, 12'000, 120, &now);
  EXPECT_EQ(q.level(), (RenderLevel{1, 0.5}));
  // The machine is quiet again: 4 ms at 1/2 predicts 9 ms at 3/4 and, once
  // there, 9 × 1/0.75² = 16 ms at full size: both fit.
  Feed(&q, 4'000, 20, &now);
  EXPECT_EQ(q.level(), (RenderLevel{1, 0.75}));
  Feed(&q, 9'000, 60, &now);
  EXPECT_EQ(q.level(), (RenderLevel{1, 1.0}));
  EXPECT_EQ(q.steps_up(), 2);
}

TEST(RenderQualityTest, AStepUpThatFallsBackWaitsLongerBeforeTheNextTry) {
  RenderQuality q(1);
  Micros now = 0;
  Feed(&q, 30'000, 15, &now);  // behind: down to 3/4
  ASSERT_EQ(q.index(), 1);
  EXPECT_EQ(q.up_hold_us(), RenderQuality::kHoldUs);
  // The CPU comes and goes: up when it is there, down again when it is not.
  Feed(&q, 4'000, 45, &now);
  ASSERT_EQ(q.index(), 0);
  Feed(&q, 30'000, 30, &now);  // down after the 1 s hold, within the probe: a failed try
  ASSERT_EQ(q.index(), 1);
  EXPECT_EQ(q.up_hold_us(), 2 * RenderQuality::kHoldUs);
  // With headroom at once, it waits the doubled hold (2 s = 60 renders,
  // 15 of them already gone).
  const int64_t ups = q.steps_up();
  Feed(&q, 4'000, 40, &now);
  EXPECT_EQ(q.index(), 1);
  Feed(&q, 4'000, 15, &now);
  EXPECT_EQ(q.index(), 0);
  EXPECT_EQ(q.steps_up(), ups + 1);
  // Every failed try doubles the wait, up to 16 s.
  for (int i = 0; i < 8; ++i) {
    Feed(&q, 30'000, 45, &now);
    Feed(&q, 4'000, static_cast<int>(q.up_hold_us() / kPeriod) + 20, &now);
  }
  EXPECT_EQ(q.up_hold_us(), RenderQuality::kMaxUpHoldUs);
  // A step up that holds for 3 s brings the wait back to 1 s.
  Feed(&q, 4'000, 100, &now);
  EXPECT_EQ(q.index(), 0);
  EXPECT_EQ(q.up_hold_us(), RenderQuality::kHoldUs);
}

TEST(RenderQualityTest, DescribesLevelsForTheLog) {
  EXPECT_EQ(DescribeRenderLevel({4, 1.0}), "4x MSAA, full size");
  EXPECT_EQ(DescribeRenderLevel({1, 0.5}), "1 sample, 1/2 size");
}

}  // namespace
}  // namespace mimic
