#include "receiver/playout/playout_pipeline.h"

#include <gtest/gtest.h>

#include "tests/receiver/playout/raw_test_codec.h"

namespace mimic {
namespace {

constexpr uint32_t kInterval = 33'333;

std::vector<MotorFrame> Frames(uint32_t first, uint32_t count) {
  std::vector<MotorFrame> v;
  for (uint32_t k = 0; k < count; ++k) {
    MotorFrame f;
    f.frame_number = first + k;
    f.capture_time_us = static_cast<Micros>(first + k) * kInterval;
    f.motor[kJawOpen] = 0.5f + 0.4f * std::sin(0.2f * static_cast<float>(first + k));
    v.push_back(f);
  }
  return v;
}

TEST(PlayoutPipelineTest, AfterALossPFramesAreSkippedUntilTheNextIntraBundle) {
  PlayoutPipeline pipe(std::make_unique<testing::RawDecoder>());
  // Bundles of 3 frames, intra every 4th bundle (every 12 frames).
  const Micros net = 30'000;
  for (uint32_t b = 0; b < 12; ++b) {
    const uint32_t first = 3 * b;
    if (b == 5) continue;  // lost: bundles 6, 7 are P-frames, 8 is intra
    auto bundle = testing::RawEncode(Frames(first, 3), kInterval, b % 4 == 0);
    const Micros arrival = static_cast<Micros>(first + 2) * kInterval + net;
    pipe.PushBundle(bundle, arrival);
    pipe.Render(arrival);
  }
  pipe.Render(40 * kInterval + 500'000);
  const Counters c = pipe.counters();
  EXPECT_EQ(c.frames_lost, 3u);
  EXPECT_EQ(c.frames_undecodable, 6u);  // bundles 6 and 7
  EXPECT_EQ(c.frames_received, 33u);
}

TEST(PlayoutPipelineTest, LatestPlayoutShowsEachFrameWhenItArrivesWithOnlyItsTransit) {
  PlayoutConfig latest;
  latest.mode = PlayoutMode::kLatest;
  PlayoutPipeline pipe(std::make_unique<testing::RawDecoder>(), {}, latest);
  PlayoutPipeline smooth(std::make_unique<testing::RawDecoder>());
  // One frame a packet with a varying transit of 4..10 ms.
  for (uint32_t n = 0; n < 60; ++n) {
    const Micros transit = 4'000 + (n * 7'919) % 6'000;
    const Micros arrival = static_cast<Micros>(n) * kInterval + transit;
    auto bundle = testing::RawEncode(Frames(n, 1), kInterval, n % 10 == 0);
    pipe.PushBundle(bundle, arrival);
    smooth.PushBundle(bundle, arrival);
    const RenderedFrame r = pipe.Render(arrival);
    ASSERT_EQ(r.state, PlayoutState::kPlaying) << n;
    EXPECT_EQ(r.frame_b, n);
    EXPECT_EQ(arrival - r.cursor_us, transit) << n;
    EXPECT_NEAR(r.motor[kJawOpen], Frames(n, 1)[0].motor[kJawOpen], 1e-6);
    // The jitter-buffered playout shows an older instant at the same time.
    EXPECT_GE(arrival - smooth.Render(arrival).cursor_us, transit) << n;
  }
  EXPECT_EQ(pipe.playout_delay_us(), 0);
  EXPECT_GT(smooth.playout_delay_us(), 0);
}

TEST(PlayoutPipelineTest, NewSessionResetsAndPeerLossEasesToNeutral) {
  PlayoutPipeline pipe(std::make_unique<testing::RawDecoder>());
  SessionEvent connected{SessionEventKind::kConnected, 1, {}, ""};
  pipe.OnSessionEvent(connected, 0);
  for (uint32_t b = 0; b < 10; ++b) {
    auto bundle = testing::RawEncode(Frames(3 * b, 3), kInterval, true);
    pipe.PushBundle(bundle, (3 * b + 2) * kInterval + 20'000);
  }
  RenderedFrame r = pipe.Render(15 * kInterval);
  EXPECT_EQ(r.state, PlayoutState::kPlaying);
  SessionEvent lost{SessionEventKind::kPeerLost, 1, {}, ""};
  pipe.OnSessionEvent(lost, 15 * kInterval);
  r = pipe.Render(15 * kInterval + 600'000);
  EXPECT_EQ(r.state, PlayoutState::kEnded);
  EXPECT_TRUE(r.motor.isApprox(NeutralMotorVector()));
  EXPECT_EQ(pipe.buffered_bundles(), 0u);
  EXPECT_EQ(pipe.buffered_frames(), 0u);
}

TEST(PlayoutPipelineTest, CorruptPayloadIsSkippedAndCounted) {
  PlayoutPipeline pipe(std::make_unique<testing::RawDecoder>());
  auto bad = testing::RawEncode(Frames(0, 3), kInterval, true);
  bad.payload.resize(bad.payload.size() - 1);
  pipe.PushBundle(bad, 100'000);
  auto good = testing::RawEncode(Frames(3, 3), kInterval, true);
  pipe.PushBundle(good, 200'000);
  pipe.Render(300'000);
  EXPECT_EQ(pipe.counters().frames_undecodable, 3u);
  EXPECT_GT(pipe.buffered_frames(), 0u);  // the good bundle decoded
}

}  // namespace
}  // namespace mimic
