#include "receiver/playout/playout_pipeline.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/codec/motor_codec.h"
#include "common/transport/receiver_session.h"
#include "common/transport/sender_session.h"
#include "receiver/playout/motor_bundle_decoder.h"
#include "sender/pipeline/motor_stream.h"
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

// A render on arrival waits for news: copies of frames already here (the
// loss protection's redundancy and repeats) must not wake it.
TEST(PlayoutPipelineTest, OnlyABundleThatBringsANewFrameSaysSo) {
  PlayoutConfig latest;
  latest.mode = PlayoutMode::kLatest;
  PlayoutPipeline pipe(std::make_unique<testing::RawDecoder>(), {}, latest);
  auto bundle = [](uint32_t n) { return testing::RawEncode(Frames(n, 1), kInterval, n == 0); };
  EXPECT_TRUE(pipe.PushBundle(bundle(0), 5'000));
  EXPECT_FALSE(pipe.PushBundle(bundle(0), 6'000));  // a repeat
  EXPECT_TRUE(pipe.PushBundle(bundle(1), kInterval + 5'000));
  EXPECT_FALSE(pipe.PushBundle(bundle(0), kInterval + 6'000));  // a redundant copy
  // Frame 3 waits for 2 (a hole): nothing new to show yet.
  EXPECT_FALSE(pipe.PushBundle(bundle(3), 3 * kInterval + 5'000));
  EXPECT_TRUE(pipe.PushBundle(bundle(2), 3 * kInterval + 6'000));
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

// A forged bundle far ahead with a payload that does not decode is dropped
// before the jitter buffer; the real stream keeps playing.
TEST(PlayoutPipelineTest, AForgedFarFutureBundleDoesNotStopTheStream) {
  PlayoutPipeline pipe(std::make_unique<testing::RawDecoder>());
  const Micros net = 30'000;
  auto push = [&](uint32_t first) {
    auto bundle = testing::RawEncode(Frames(first, 3), kInterval, first % 12 == 0);
    const Micros arrival = static_cast<Micros>(first + 2) * kInterval + net;
    pipe.PushBundle(bundle, arrival);
    pipe.Render(arrival);
  };
  for (uint32_t b = 0; b < 4; ++b) push(3 * b);
  EncodedBundle forged;
  forged.first_frame = 100'000;
  forged.frame_count = 10;
  forged.capture_time_us = 12 * kInterval;
  forged.frame_interval_us = kInterval;
  forged.starts_with_intra = true;
  forged.payload = "\x13\x37\xde\xad\xbe\xef\x01\x02";
  pipe.PushBundle(forged, 14 * kInterval + net);
  for (uint32_t b = 4; b < 12; ++b) push(3 * b);
  pipe.Render(40 * kInterval + 500'000);
  const Counters c = pipe.counters();
  EXPECT_EQ(c.bundles_out_of_window, 1u);
  EXPECT_EQ(c.frames_received, 36u);
  EXPECT_EQ(c.frames_lost + c.frames_late + c.frames_undecodable, 0u);
}

// The live path of mimic-send → mimic-recv --out-video: one frame a packet
// at 24 fps (franck.mp4), a loopback transit of 1-4 ms, and the render
// clock ticking at the same 24 fps in some fixed phase to the frames. Once
// the jitter allowance has shrunk to its floor (20 ms, less than a frame
// interval), the smooth playout must still have the frame after its cursor
// to interpolate towards: every render plays the stream, none conceals,
// and the face shows the stream's value at the cursor. (It used to run
// past the newest frame for part of every interval; the concealment clock
// carried over the brief plays between, so the face eased to neutral and
// stayed there for seconds while every frame arrived.)
TEST(PlayoutPipelineTest, ALiveStreamAtTheRenderRateIsFollowedOnceTheAllowanceHasShrunk) {
  constexpr uint32_t kInterval24 = 41'666;  // mimic-send's 1e6 / 24
  constexpr Micros kRenderPeriod = 41'666;  // RenderClock at --fps 24
  constexpr Micros kT0 = 5'000'000;
  constexpr uint32_t kFrames = 24 * 60;
  auto jaw = [](double t_us) { return 0.5 + 0.4 * std::sin(2 * M_PI * 0.7 * t_us / 1e6); };
  for (Micros phase = 0; phase < kRenderPeriod; phase += 5'000) {
    PlayoutPipeline pipe(std::make_unique<testing::RawDecoder>());
    uint32_t next_frame = 0;
    Micros next_render = kT0 + phase;
    auto capture = [&](uint32_t n) { return kT0 + static_cast<Micros>(n) * kInterval24; };
    auto arrival = [&](uint32_t n) { return capture(n) + 1'000 + (n * 7'919) % 3'000; };
    int renders = 0, concealed = 0;
    double max_error = 0;
    Micros last_new = -1, max_wait = 0;
    uint32_t last_b = 0;
    while (next_frame < kFrames) {
      if (arrival(next_frame) <= next_render) {
        MotorFrame f;
        f.frame_number = next_frame;
        f.capture_time_us = capture(next_frame);
        f.motor[kJawOpen] = static_cast<float>(jaw(static_cast<double>(f.capture_time_us)));
        pipe.PushBundle(testing::RawEncode({f}, kInterval24, next_frame % 30 == 0),
                        arrival(next_frame));
        ++next_frame;
        continue;
      }
      const Micros now = next_render;
      next_render += kRenderPeriod;
      const RenderedFrame r = pipe.Render(now);
      if (now < kT0 + 30'000'000) continue;  // the allowance shrinks from 60 to 20 ms
      ++renders;
      if (r.state != PlayoutState::kPlaying) {
        ++concealed;
        continue;
      }
      // Linear interpolation of a 0.7 Hz sine between frames 41.7 ms apart.
      max_error =
          std::max(max_error, std::fabs(r.motor[kJawOpen] - jaw(static_cast<double>(r.cursor_us))));
      if (last_new < 0 || r.frame_b != last_b) {
        if (last_new >= 0) max_wait = std::max(max_wait, now - last_new);
        last_new = now;
        last_b = r.frame_b;
      }
    }
    SCOPED_TRACE(::testing::Message() << "render phase " << phase / 1000 << " ms");
    EXPECT_EQ(pipe.playout_delay_us(), 20'000);
    EXPECT_EQ(pipe.counters().frames_lost, 0u);
    EXPECT_GT(renders, 24 * 25);
    EXPECT_EQ(concealed, 0);
    EXPECT_LT(max_error, 0.01);
    EXPECT_LE(max_wait, 2 * kRenderPeriod);
  }
}

// A receiver whose session opens 387 ms into a stream joins it mid-way
// between intra frames, and it starts every session afresh. The sender
// session holds P bundles back until the session's first intra, and the
// sender forces one when a session opens, so nothing the receiver gets is
// undecodable (docs/session.md).
struct JoinedMidStream {
  Counters counters;
  uint64_t frames_sent = 0;
};
JoinedMidStream JoinMidStream(bool force_intra_on_new_session) {
  const PeerAddress tx_addr = *ParsePeerAddress("10.0.0.1", 4000);
  const PeerAddress rx_addr = *ParsePeerAddress("10.0.0.2", 5004);
  SenderSession sender({}, rx_addr);
  ReceiverSession receiver({});
  PlayoutPipeline pipe(std::make_unique<MotorBundleDecoder>());
  // Intra every 30 frames; the sender's policy for a new session.
  MotorStream stream(std::make_unique<MotorFrameEncoder>(MotorCodecConfig::LowLatency()),
                     static_cast<uint32_t>(kInterval));
  Outbox to_rx, to_tx;
  std::vector<EncodedBundle> bundles;
  JoinedMidStream result;
  const Micros t0 = 1'000'000;
  for (uint32_t n = 0; n < 90; ++n) {
    const Micros now = t0 + static_cast<Micros>(n) * kInterval;
    if (n == 12) sender.Start(now, &to_rx);  // 387 ms after the first frame
    for (int round = 0; round < 3; ++round) {
      for (auto& o : to_rx) {
        receiver.OnDatagram(tx_addr, o.bytes, now, &to_tx, &bundles);
        for (const SessionEvent& e : receiver.TakeEvents()) pipe.OnSessionEvent(e, now);
      }
      to_rx.clear();
      for (auto& o : to_tx) sender.OnDatagram(rx_addr, o.bytes, now, &to_rx);
      to_tx.clear();
    }
    MotorVector y = NeutralMotorVector();
    y[kJawOpen] = 0.5f + 0.3f * std::sin(0.3f * static_cast<float>(n));
    // A stream that never learns of the session cannot force its intra.
    const uint64_t generation = force_intra_on_new_session ? sender.session_generation() : 0;
    for (const EncodedBundle& b : stream.Push(n, now, y, generation).bundles) {
      if (sender.SendBundle(b, now, &to_rx)) result.frames_sent += b.frame_count;
    }
    for (auto& o : to_rx) receiver.OnDatagram(tx_addr, o.bytes, now + 5'000, &to_tx, &bundles);
    to_rx.clear();
    for (EncodedBundle& b : bundles) pipe.PushBundle(std::move(b), now + 5'000);
    bundles.clear();
    pipe.Render(now + 5'000);
  }
  pipe.Render(t0 + 100 * kInterval + 500'000);
  result.counters = pipe.counters();
  return result;
}

TEST(PlayoutPipelineTest, AReceiverThatJoinsMidStreamGetsNoUndecodableFrames) {
  // A sender that does not force an intra on a new session: frames 12..29
  // are held back at the sender instead of skipped as undecodable.
  const JoinedMidStream plain = JoinMidStream(false);
  EXPECT_EQ(plain.counters.frames_undecodable, 0u);
  EXPECT_EQ(plain.counters.frames_lost, 0u);
  EXPECT_EQ(plain.frames_sent, 60u);  // from the intra at frame 30
  EXPECT_EQ(plain.counters.frames_received, 60u);
  // A sender that forces one: the session's first frame is intra.
  const JoinedMidStream forced = JoinMidStream(true);
  EXPECT_EQ(forced.counters.frames_undecodable, 0u);
  EXPECT_EQ(forced.counters.frames_lost, 0u);
  EXPECT_GE(forced.frames_sent, 77u);
  EXPECT_EQ(forced.counters.frames_received, forced.frames_sent);
}

}  // namespace
}  // namespace mimic
