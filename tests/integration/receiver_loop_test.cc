// The receiver's whole loop over real UDP on loopback, without a display:
// a sender's stream through NetworkSource and Receiver into a NullSink.
#include "receiver/pipeline/receiver.h"

#include <gtest/gtest.h>

#include "tests/integration/loopback_harness.h"

namespace mimic::testing {
namespace {

using namespace std::chrono_literals;

// Under a sanitizer the loop runs several times slower than the stream, so
// its pace is asserted in the plain build only; the sanitized passes check
// that the same loop runs clean and still plays the stream.
// (GCC defines __SANITIZE_*__; clang 14 only answers __has_feature.)
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define MIMIC_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define MIMIC_SANITIZED 1
#endif
#endif
#ifdef MIMIC_SANITIZED
constexpr bool kTimed = false;
#else
constexpr bool kTimed = true;
#endif

TEST(ReceiverLoopTest, TheStreamDrivesTheFaceAndTheStatsSayHowItWent) {
  auto rx = ReceiverNode::Start("127.0.0.1", 0);
  ASSERT_TRUE(rx.ok());
  auto tx = SenderNode::Start((*rx)->address());
  ASSERT_TRUE(tx.ok());
  NullSink sink;
  std::vector<ReceiverStats> running;
  ReceiverOptions o{.fps = 30, .duration_s = 2.5, .stats_every_us = 500'000};
  o.on_stats = [&](const ReceiverStats& s) { running.push_back(s); };
  Receiver receiver(*(*rx)->source, sink, SteadyClock::Get(), o);
  const std::atomic<bool> stop{false};
  const auto stats = receiver.Run(stop);
  ASSERT_TRUE(stats.ok()) << stats.status().ToString();
  EXPECT_TRUE(stats->final);
  EXPECT_EQ(stats->frames_rendered, sink.frames());
  if (kTimed) {
    EXPECT_GE(sink.frames(), 40) << "about 30 renders a second for 2.5 s";
  }
  EXPECT_GE(stats->frames_received, 30u);
  EXPECT_EQ(stats->frames_lost, 0u);
  EXPECT_GT(stats->muscle_range, 0.3) << "the scripted jaw and smile reached the face";
  EXPECT_GT(stats->latency_samples, 0u);
  EXPECT_GT(stats->latency_p50_ms, 0);
  if (kTimed) {
    EXPECT_LT(stats->latency_p50_ms, 1000);
  }
  EXPECT_GE(stats->video_start_frame, 0);
  EXPECT_EQ(stats->playout, "smooth");
  ASSERT_GE(running.size(), 2u);
  EXPECT_FALSE(running.back().final);
  EXPECT_LE(running.front().frames_rendered, running.back().frames_rendered);
}

TEST(ReceiverLoopTest, LatestPlayoutRenderingOnArrivalShowsEachFrameSoon) {
  PlayoutConfig latest;
  latest.mode = PlayoutMode::kLatest;
  auto rx = ReceiverNode::Start("127.0.0.1", 0, {}, false, latest);
  ASSERT_TRUE(rx.ok());
  auto tx = SenderNode::Start((*rx)->address(), {}, "", 1);
  ASSERT_TRUE(tx.ok());
  NullSink sink;
  ReceiverOptions o{.fps = 30,
                    .latest_playout = true,
                    .render_on_arrival = true,
                    .duration_s = 2.0,
                    .playout_name = "latest"};
  ASSERT_TRUE(Receiver::Validate(o).ok());
  Receiver receiver(*(*rx)->source, sink, SteadyClock::Get(), o);
  const std::atomic<bool> stop{false};
  const auto stats = receiver.Run(stop);
  ASSERT_TRUE(stats.ok());
  EXPECT_GT(stats->latency_samples, 0u);
  if (kTimed) {
    EXPECT_GE(stats->latency_samples, 20u);
  }
  EXPECT_DOUBLE_EQ(stats->playout_delay_ms, 0) << "no jitter allowance in latest playout";
  if (kTimed) {
    EXPECT_LT(stats->latency_p50_ms, 200);
  }
  EXPECT_GT(stats->muscle_range, 0.3);
}

}  // namespace
}  // namespace mimic::testing
