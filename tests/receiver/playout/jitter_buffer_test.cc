#include "receiver/playout/jitter_buffer.h"

#include <gtest/gtest.h>

#include <random>

namespace mimic {
namespace {

constexpr uint32_t kInterval = 33333;

EncodedBundle B(uint32_t first, uint32_t count = 3, bool intra = true) {
  EncodedBundle b;
  b.first_frame = first;
  b.frame_count = count;
  b.capture_time_us = static_cast<Micros>(first) * kInterval;
  b.frame_interval_us = kInterval;
  b.starts_with_intra = intra;
  b.payload.push_back('x');
  return b;
}

std::vector<uint32_t> Firsts(const std::vector<ReleasedBundle>& r) {
  std::vector<uint32_t> out;
  for (const auto& x : r) out.push_back(x.bundle.first_frame);
  return out;
}

TEST(JitterBufferTest, ReordersIntoFrameOrder) {
  JitterBuffer jb;
  const Micros net = 50'000;
  jb.Push(B(0), B(0).capture_time_us + net);
  jb.Push(B(6), B(6).capture_time_us + net);
  jb.Push(B(3), B(6).capture_time_us + net + 1000);
  std::vector<ReleasedBundle> out;
  jb.PopReady(B(6).capture_time_us + net + 2000, &out);
  EXPECT_EQ(Firsts(out), (std::vector<uint32_t>{0, 3, 6}));
  for (const auto& r : out) EXPECT_FALSE(r.after_gap);
  EXPECT_EQ(jb.counters().frames_received, 9u);
  EXPECT_EQ(jb.counters().frames_lost, 0u);
}

TEST(JitterBufferTest, DuplicatesAreDroppedAndCountedBeforeAndAfterRelease) {
  JitterBuffer jb;
  jb.Push(B(0), 10);
  jb.Push(B(3), 20);
  jb.Push(B(3), 30);  // while pending
  std::vector<ReleasedBundle> out;
  jb.PopReady(40, &out);
  ASSERT_EQ(out.size(), 2u);
  jb.Push(B(0), 50);  // after release
  jb.PopReady(60, &out);
  EXPECT_EQ(out.size(), 2u);
  EXPECT_EQ(jb.counters().frames_duplicate, 6u);
  EXPECT_EQ(jb.counters().frames_received, 6u);
}

TEST(JitterBufferTest, GapIsWaitedForUntilItsPlayoutTimeThenDeclaredLost) {
  JitterBuffer jb;
  const Micros net = 40'000;
  jb.Push(B(0), B(0).capture_time_us + net);
  std::vector<ReleasedBundle> out;
  jb.PopReady(B(0).capture_time_us + net, &out);
  ASSERT_EQ(out.size(), 1u);
  out.clear();
  jb.Push(B(6), B(6).capture_time_us + net);  // 3..5 missing
  // Frame 3's playout time is capture(3) + offset.
  const Micros deadline = B(3).capture_time_us + jb.offset_us();
  jb.PopReady(deadline - 1, &out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(jb.size(), 1u);
  jb.PopReady(deadline, &out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].bundle.first_frame, 6u);
  EXPECT_TRUE(out[0].after_gap);
  EXPECT_EQ(jb.counters().frames_lost, 3u);
  // The lost bundle turning up now is late, not received, and no longer lost.
  jb.Push(B(3), deadline + 10'000);
  EXPECT_EQ(jb.counters().frames_late, 3u);
  EXPECT_EQ(jb.counters().frames_lost, 0u);
  EXPECT_EQ(jb.counters().frames_received, 6u);
}

TEST(JitterBufferTest, EveryFrameIsCountedOnceAfterAStallThatReorders) {
  // A 387 ms stall holds bundles 3..12 (one frame each); they come out in
  // reverse, so the newest is at the head first and the gap before it is
  // given up; the rest then arrive late. Each frame lands in one counter.
  JitterBuffer jb;
  const Micros net = 5'000;
  std::vector<ReleasedBundle> out;
  for (uint32_t f = 0; f < 3; ++f) {
    jb.Push(B(f, 1), B(f, 1).capture_time_us + net);
    jb.PopReady(B(f, 1).capture_time_us + net, &out);
  }
  const Micros burst = B(3, 1).capture_time_us + 387'000;
  for (uint32_t f = 12; f >= 3; --f) {
    jb.Push(B(f, 1), burst);
    jb.PopReady(burst, &out);
  }
  jb.Push(B(5, 1), burst + 1'000);  // a second copy of a late one
  for (uint32_t f = 13; f < 20; ++f) {
    jb.Push(B(f, 1), B(f, 1).capture_time_us + net);
    jb.PopReady(B(f, 1).capture_time_us + net, &out);
  }
  const Counters& c = jb.counters();
  EXPECT_EQ(c.frames_lost, 0u);  // every frame arrived
  EXPECT_EQ(c.frames_late, 9u);  // 3..11, after 12 was released
  EXPECT_EQ(c.frames_duplicate, 1u);
  EXPECT_EQ(c.frames_received, 11u);  // 0..2, 12, 13..19
  EXPECT_EQ(c.frames_lost + c.frames_late + c.frames_received, 20u);
}

TEST(JitterBufferTest, ALateBundleInsideALongerGapLeavesTheRestLost) {
  JitterBuffer jb;
  std::vector<ReleasedBundle> out;
  jb.Push(B(0), B(0).capture_time_us + 10'000);
  jb.Push(B(12), B(12).capture_time_us + 10'000);  // 3..11 missing
  jb.PopReady(B(12).capture_time_us + 500'000, &out);
  ASSERT_EQ(jb.counters().frames_lost, 9u);
  jb.Push(B(6), B(12).capture_time_us + 600'000);  // the middle bundle, late
  EXPECT_EQ(jb.counters().frames_lost, 6u);
  EXPECT_EQ(jb.counters().frames_late, 3u);
  jb.Push(B(9), B(12).capture_time_us + 600'000);
  jb.Push(B(3), B(12).capture_time_us + 600'000);
  EXPECT_EQ(jb.counters().frames_lost, 0u);
  EXPECT_EQ(jb.counters().frames_late, 9u);
}

TEST(JitterBufferTest, LatePacketGrowsTheDelayAndCalmShrinksItSlowly) {
  JitterBuffer jb;
  Micros t = 0;
  uint32_t f = 0;
  auto push_on_time = [&](Micros extra) {
    jb.Push(B(f), B(f).capture_time_us + 30'000 + extra);
    std::vector<ReleasedBundle> out;
    jb.PopReady(B(f).capture_time_us + 30'000 + extra, &out);
    t = B(f).capture_time_us;
    f += 3;
  };
  for (int i = 0; i < 70; ++i) push_on_time(0);
  EXPECT_EQ(jb.delay_us(), 20'000);  // no jitter: the lower bound
  // Skip a bundle so it is declared lost, then deliver it 150 ms late.
  const uint32_t skipped = f;
  f += 3;
  push_on_time(0);
  std::vector<ReleasedBundle> out;
  jb.PopReady(B(f).capture_time_us + 200'000, &out);
  jb.Push(B(skipped), B(skipped).capture_time_us + 30'000 + 150'000);
  EXPECT_EQ(jb.counters().frames_late, 3u);
  const Micros grown = jb.delay_us();
  EXPECT_GE(grown, 150'000);
  EXPECT_LE(grown, 300'000);
  // One second of calm gives back at most 1 % of that second (10 ms).
  for (int i = 0; i < 10; ++i) push_on_time(0);
  EXPECT_LT(jb.delay_us(), grown);
  EXPECT_GE(jb.delay_us(), grown - 12'000);
  (void)t;
}

TEST(JitterBufferTest, DelayTracksTheJitterPercentileWithinBounds) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> jitter(0, 100'000);
  JitterBuffer jb;
  for (uint32_t f = 0; f < 3 * 200; f += 3) {
    jb.Push(B(f), B(f).capture_time_us + 20'000 + jitter(rng));
    std::vector<ReleasedBundle> out;
    jb.PopReady(B(f).capture_time_us, &out);
  }
  // Uniform 0..100 ms: the 95th percentile of the spread is ~95 ms.
  EXPECT_GE(jb.delay_us(), 80'000);
  EXPECT_LE(jb.delay_us(), 110'000);
  JitterBufferConfig c;
  c.max_delay_us = 50'000;
  c.initial_delay_us = 50'000;
  JitterBuffer capped(c);
  for (uint32_t f = 0; f < 3 * 100; f += 3) capped.Push(B(f), B(f).capture_time_us + jitter(rng));
  EXPECT_EQ(capped.delay_us(), 50'000);
}

TEST(JitterBufferTest, FrameNumbersWrapAround) {
  JitterBuffer jb;
  const uint32_t start = UINT32_MAX - 4;
  for (uint32_t k = 0; k < 4; ++k) {
    EncodedBundle b = B(start + 3 * k);
    b.capture_time_us = 1'000'000 + k * 3 * kInterval;
    jb.Push(b, b.capture_time_us + 10'000);
  }
  std::vector<ReleasedBundle> out;
  jb.PopReady(5'000'000, &out);
  EXPECT_EQ(Firsts(out), (std::vector<uint32_t>{start, start + 3, start + 6, start + 9}));
  EXPECT_EQ(jb.counters().frames_lost, 0u);
}

TEST(JitterBufferTest, HeldBundlesAreBoundedByCapacity) {
  JitterBufferConfig c;
  c.capacity = 16;
  JitterBuffer jb(c);
  jb.Push(B(0), 0);
  std::vector<ReleasedBundle> out;
  jb.PopReady(0, &out);
  // Bundle 3 never comes; 1000 later bundles arrive "instantly" (before
  // their deadline): the buffer must not hold more than its capacity.
  for (uint32_t k = 2; k < 1000; ++k) {
    jb.Push(B(3 * k), 0);
    jb.PopReady(0, &out);
    ASSERT_LE(jb.size(), c.capacity + 1);
  }
  EXPECT_EQ(jb.counters().frames_lost, 3u);
}


// One forged bundle 100,000 frames ahead (the unkeyed attack of issue 16)
// must neither be released nor move the stream: without the window the
// buffer declared every frame before it lost and the real stream late.
TEST(JitterBufferTest, AFarFutureBundleThatDoesNotDecodeAloneIsDroppedAndTheStreamGoesOn) {
  JitterBuffer jb;
  const Micros net = 20'000;
  std::vector<ReleasedBundle> out;
  for (uint32_t k = 0; k < 4; ++k) {
    jb.Push(B(3 * k), B(3 * k).capture_time_us + net);
    jb.PopReady(B(3 * k).capture_time_us + net, &out);
  }
  EncodedBundle forged = B(100'000, 10, /*intra=*/true);
  forged.capture_time_us = B(12).capture_time_us;
  EXPECT_TRUE(jb.OutsideWindow(forged.first_frame, forged.frame_count, kInterval));
  jb.Push(forged, B(12).capture_time_us + net, /*decodes_alone=*/false);
  for (uint32_t k = 4; k < 8; ++k) {
    jb.Push(B(3 * k), B(3 * k).capture_time_us + net);
    jb.PopReady(B(3 * k).capture_time_us + net, &out);
  }
  EXPECT_EQ(Firsts(out), (std::vector<uint32_t>{0, 3, 6, 9, 12, 15, 18, 21}));
  EXPECT_EQ(jb.counters().bundles_out_of_window, 1u);
  EXPECT_EQ(jb.counters().frames_lost, 0u);
  EXPECT_EQ(jb.counters().frames_late, 0u);
  EXPECT_EQ(jb.counters().frames_received, 24u);
}

TEST(JitterBufferTest, AFarBundleThatDecodesAloneMovesTheStreamThere) {
  JitterBuffer jb;
  std::vector<ReleasedBundle> out;
  jb.Push(B(0), B(0).capture_time_us + 10'000);
  jb.PopReady(B(0).capture_time_us + 10'000, &out);
  const EncodedBundle far = B(50'000);
  jb.Push(far, far.capture_time_us + 10'000, /*decodes_alone=*/true);
  jb.Push(B(50'003), B(50'003).capture_time_us + 10'000);
  jb.PopReady(B(50'003).capture_time_us + 10'000, &out);
  EXPECT_EQ(Firsts(out), (std::vector<uint32_t>{0, 50'000, 50'003}));
  EXPECT_TRUE(out[1].after_gap);
  EXPECT_EQ(jb.counters().frames_lost, 0u);
  EXPECT_EQ(jb.counters().bundles_out_of_window, 0u);
}

// A bundle far behind the playout point is not "late" either: it would
// otherwise stretch the jitter allowance by its forged lateness.
TEST(JitterBufferTest, AFarPastBundleIsDroppedWithoutGrowingTheDelay) {
  JitterBuffer jb;
  std::vector<ReleasedBundle> out;
  const uint32_t start = 90'000;
  for (uint32_t k = 0; k < 4; ++k) {
    jb.Push(B(start + 3 * k), B(start + 3 * k).capture_time_us + 20'000);
    jb.PopReady(B(start + 3 * k).capture_time_us + 20'000, &out);
  }
  const Micros delay = jb.delay_us();
  EncodedBundle old = B(10);
  jb.Push(old, B(start + 12).capture_time_us + 20'000, /*decodes_alone=*/true);
  EXPECT_EQ(jb.delay_us(), delay);
  EXPECT_EQ(jb.counters().frames_late, 0u);
  EXPECT_EQ(jb.counters().bundles_out_of_window, 1u);
}

}  // namespace
}  // namespace mimic
