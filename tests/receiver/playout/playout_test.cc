#include "receiver/playout/playout.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mimic {
namespace {

constexpr Micros kInterval = 33'333;

MotorFrame F(uint32_t n, float jaw) {
  MotorFrame f;
  f.frame_number = n;
  f.capture_time_us = static_cast<Micros>(n) * kInterval;
  f.motor[kJawOpen] = jaw;
  return f;
}

TEST(PlayoutTest, InterpolatesLinearlyBetweenFramesAtTheRenderRate) {
  Playout p;
  for (uint32_t n = 0; n < 10; ++n) p.Push(F(n, 0.1f * static_cast<float>(n % 5)));
  const Micros offset = 100'000;
  // First render sets the cursor to now − offset.
  RenderedFrame r = p.Render(kInterval + offset, offset);
  EXPECT_EQ(r.state, PlayoutState::kPlaying);
  EXPECT_NEAR(r.motor[kJawOpen], 0.1f, 1e-5);
  // 60 Hz render: halfway between frames 2 and 3 (capture 66.7 / 100 ms).
  r = p.Render(83'333 + offset, offset);
  EXPECT_EQ(r.frame_a, 2u);
  EXPECT_EQ(r.frame_b, 3u);
  EXPECT_NEAR(r.alpha, 0.5f, 1e-3);
  EXPECT_NEAR(r.motor[kJawOpen], 0.25f, 1e-3);
}

TEST(PlayoutTest, LossIsHeldBrieflyThenEasesToNeutral) {
  PlayoutConfig c;
  Playout p(c);
  for (uint32_t n = 0; n < 4; ++n) p.Push(F(n, 0.8f));
  const Micros offset = 50'000;
  // Render at 1 kHz so times are exact to 1 ms; the cursor follows now − offset.
  Micros now = offset;
  RenderedFrame r = p.Render(now, offset);
  while (r.state == PlayoutState::kPlaying) r = p.Render(now += 1000, offset);
  // Concealment began once the cursor passed the newest frame (frame 3).
  const Micros began = now;
  EXPECT_GE(began - offset, 3 * kInterval);
  EXPECT_LE(began - offset, 3 * kInterval + 1000);
  EXPECT_EQ(r.state, PlayoutState::kHolding);
  while (now < began + c.hold_us) {
    r = p.Render(now += 1000, offset);
    ASSERT_EQ(r.state, PlayoutState::kHolding);
    ASSERT_NEAR(r.motor[kJawOpen], 0.8f, 1e-5);
  }
  // ... then ease: halfway through the ease the smoothstep is at 0.5.
  while (now < began + c.hold_us + c.ease_us / 2) r = p.Render(now += 1000, offset);
  EXPECT_EQ(r.state, PlayoutState::kEasing);
  EXPECT_NEAR(r.motor[kJawOpen], 0.4f, 0.01f);
  while (now < began + c.hold_us + c.ease_us) r = p.Render(now += 1000, offset);
  EXPECT_NEAR(r.motor[kJawOpen], NeutralMotorVector()[kJawOpen], 1e-5);
  EXPECT_NEAR(r.motor[kHeadScale], 1.0f, 1e-5);
}

TEST(PlayoutTest, ResumingAfterConcealmentCrossFadesWithoutAJump) {
  Playout p;
  for (uint32_t n = 0; n < 3; ++n) p.Push(F(n, 0.0f));
  const Micros offset = 50'000;
  Micros now = offset;
  for (; now < offset + 600'000; now += 16'667) p.Render(now, offset);
  // Frames come back at jaw 1.0.
  for (uint32_t n = 18; n < 60; ++n) p.Push(F(n, 1.0f));
  float prev = p.Render(now, offset).motor[kJawOpen];
  float max_step = 0.f;
  for (int i = 0; i < 30; ++i) {
    now += 16'667;
    const float v = p.Render(now, offset).motor[kJawOpen];
    max_step = std::max(max_step, std::fabs(v - prev));
    prev = v;
  }
  EXPECT_NEAR(prev, 1.0f, 1e-5);
  EXPECT_LT(max_step, 0.35f);  // a 100 ms fade at 60 Hz, no 0→1 jump
}

TEST(PlayoutTest, CursorNeverRunsBackwardsWhenTheDelayGrows) {
  Playout p;
  for (uint32_t n = 0; n < 100; ++n) p.Push(F(n, 0.01f * static_cast<float>(n)));
  Micros offset = 50'000;
  Micros prev = INT64_MIN;
  for (Micros now = 100'000; now < 2'000'000; now += 16'667) {
    if (now > 1'000'000) offset = 250'000;  // delay jumps by 200 ms
    const RenderedFrame r = p.Render(now, offset);
    EXPECT_GE(r.cursor_us, prev);
    prev = r.cursor_us;
  }
}

TEST(PlayoutTest, SessionEndEasesToNeutralAndOutputIsAlwaysInRange) {
  Playout p;
  MotorFrame wild = F(0, 5.0f);
  wild.motor[kHeadRoll] = std::nanf("");
  p.Push(wild);
  p.Push(F(1, 0.5f));
  RenderedFrame r = p.Render(10'000, 0);
  EXPECT_TRUE(IsInRange(r.motor));
  p.EndSession(20'000);
  r = p.Render(20'000 + 600'000, 0);
  EXPECT_EQ(r.state, PlayoutState::kEnded);
  EXPECT_TRUE(r.motor.isApprox(NeutralMotorVector()));
  EXPECT_EQ(p.size(), 0u);
}

TEST(PlayoutTest, LatestModeShowsEachFrameOnArrivalAndReportsItsCaptureTime) {
  PlayoutConfig c;
  c.mode = PlayoutMode::kLatest;
  Playout p(c);
  const Micros base = 12'000;  // transit: this frame arrived base after capture
  for (uint32_t n = 0; n < 3; ++n) {
    p.Push(F(n, 0.2f * static_cast<float>(n)));
    // Rendered the moment it arrives: exactly this frame, not a blend.
    const Micros arrival = n * kInterval + base;
    const RenderedFrame r = p.Render(arrival, base);
    EXPECT_EQ(r.state, PlayoutState::kPlaying);
    EXPECT_EQ(r.frame_a, n);
    EXPECT_EQ(r.frame_b, n);
    EXPECT_NEAR(r.motor[kJawOpen], 0.2f * static_cast<float>(n), 1e-5);
    // render time − cursor_us is the frame's true latency, the transit.
    EXPECT_EQ(arrival - r.cursor_us, base);
  }
  // Between arrivals the newest frame stays up, still playing.
  RenderedFrame r = p.Render(2 * kInterval + base + 20'000, base);
  EXPECT_EQ(r.state, PlayoutState::kPlaying);
  EXPECT_EQ(r.cursor_us, 2 * kInterval);
}

TEST(PlayoutTest, LatestModeConcealsAStaleStream) {
  PlayoutConfig c;
  c.mode = PlayoutMode::kLatest;
  Playout p(c);
  p.Push(F(0, 0.8f));
  ASSERT_EQ(p.Render(1000, 1000).state, PlayoutState::kPlaying);
  // Nothing newer for longer than latest_stale_us: hold, then ease.
  RenderedFrame r = p.Render(1000 + c.latest_stale_us + 1000, 1000);
  EXPECT_EQ(r.state, PlayoutState::kHolding);
  EXPECT_NEAR(r.motor[kJawOpen], 0.8f, 1e-5);
  r = p.Render(1000 + c.latest_stale_us + c.hold_us + c.ease_us + 2000, 1000);
  EXPECT_EQ(r.state, PlayoutState::kEasing);
  EXPECT_NEAR(r.motor[kJawOpen], NeutralMotorVector()[kJawOpen], 1e-5);
  // The stream returns: cross-fade from the calm face, no jump.
  ASSERT_EQ(p.Render(30 * kInterval, 1000).state, PlayoutState::kEasing);
  p.Push(F(30, 0.8f));
  r = p.Render(30 * kInterval + 1000, 1000);
  EXPECT_EQ(r.state, PlayoutState::kPlaying);
  EXPECT_LT(r.stream_weight, 1.f);
}

TEST(PlayoutTest, LatestModeShowsAFrameAsLateAsThePathsFramesNormallyAre) {
  PlayoutConfig c;
  c.mode = PlayoutMode::kLatest;
  Playout p(c);
  p.Push(F(0, 0.2f));
  ASSERT_EQ(p.Render(1000, 1000).state, PlayoutState::kPlaying);
  // Frame 3 arrives 140 ms after its capture on a path that spreads by
  // 100 ms: motion, not a loss, when the caller allows for the spread.
  p.Push(F(3, 0.6f));
  const Micros arrival = 3 * kInterval + 140'000;
  RenderedFrame r = p.Render(arrival, 1000, 150'000);
  EXPECT_EQ(r.state, PlayoutState::kPlaying);
  EXPECT_EQ(r.frame_b, 3u);
  // Without the allowance it would have been concealed.
  Playout q(c);
  q.Push(F(0, 0.2f));
  q.Render(1000, 1000);
  q.Push(F(3, 0.6f));
  EXPECT_EQ(q.Render(arrival, 1000).state, PlayoutState::kHolding);
}

TEST(PlayoutTest, HeldFramesAreBounded) {
  Playout p;
  for (uint32_t n = 0; n < 5000; ++n) p.Push(F(n, 0.f));
  EXPECT_LE(p.size(), Playout::kMaxFrames);
}

}  // namespace
}  // namespace mimic
