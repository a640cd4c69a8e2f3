// Real sockets on loopback through an impairment relay: loss, 200 ms bursts,
// 0-100 ms jitter, explicit reordering and duplication. The render loop runs at
// 60 Hz on this thread while sender and receiver run on their own io
// threads, as in the apps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "tests/tools/impairment_relay.h"
#include "tests/integration/loopback_harness.h"

namespace mimic::testing {
namespace {

// Error bound, as a fraction of each control's range: the raw test payload
// is exact (float rounding only); the motor codec's default quantiser has
// 128 steps across the range, so its reconstruction is within 1/256.
constexpr float kRawErrorBound = 1e-5f;
constexpr float kCodecErrorBound = 1.f / 256.f + 1e-5f;
constexpr Micros kMaxStallUs = 150'000;

struct RenderLog {
  Micros max_render_gap_us = 0;   // wall time between consecutive renders (scheduling)
  Micros max_render_call_us = 0;  // time spent inside Render (the playout blocking)
  Micros max_frozen_us = 0;       // renders showing one unchanged, not-at-rest value
  size_t max_bundles = 0;
  size_t max_frames = 0;
  // Renders with cursor after `clean_from`: the first cursor time after
  // which every render is playing the stream exactly.
  Micros exact_from_cursor = INT64_MAX;
  Micros last_inexact_cursor = INT64_MIN;
  Micros max_cursor = INT64_MIN;
  int renders = 0;
  // Renders at cursor >= clean_from: total, showing the stream above the
  // error bound, and concealing (no decodable frame in time).
  int clean_renders = 0;
  int over_bound_renders = 0;
  int concealed_renders = 0;
  int stall_concealed_renders = 0;  // concealing just after a machine stall
  float worst_error = 0.f;
  float max_stream_error = 0.f;  // of all streaming renders, fraction of range
};

// Largest error of a render against the same interpolation of the truth,
// per control as a fraction of its range.
float StreamError(const RenderedFrame& r) {
  const MotorVector a = Truth(r.frame_a);
  const MotorVector b = Truth(r.frame_b);
  const MotorVector want = a + (b - a) * r.alpha;
  float worst = 0.f;
  for (int c = 0; c < kNumControls; ++c) {
    worst = std::max(worst, std::fabs(r.motor[c] - want[c]) / (Info(c).max - Info(c).min));
  }
  return worst;
}

// Renders at 60 Hz for `duration`; inexact renders at cursor ≥ clean_from
// are recorded in last_inexact_cursor.
// A thread of this test woken this much late means the machine stalled it.
constexpr Micros kStallUs = 50'000;
// Concealment within this long after such a stall is the stall's doing.
constexpr Micros kStallShadowUs = 500'000;

void RenderFor(ReceiverNode& rx, SenderNode& tx, std::chrono::milliseconds duration,
               Micros clean_from, float bound, RenderLog* log) {
  const auto period = std::chrono::microseconds(16'667);
  auto next = std::chrono::steady_clock::now();
  const auto end = next + duration;
  Micros last_wall = SteadyClock::Get().NowMicros();
  Micros frozen_since = last_wall;
  Micros last_render_stall = INT64_MIN / 2;
  MotorVector last = NeutralMotorVector();
  while (std::chrono::steady_clock::now() < end) {
    next += period;
    std::this_thread::sleep_until(next);
    const Micros now = SteadyClock::Get().NowMicros();
    const RenderedFrame r = rx.pipe->Render(now);
    const Micros done = SteadyClock::Get().NowMicros();
    ++log->renders;
    log->max_render_gap_us = std::max(log->max_render_gap_us, done - last_wall);
    log->max_render_call_us = std::max(log->max_render_call_us, done - now);
    if (done - last_wall > kStallUs) last_render_stall = done;
    last_wall = done;
    // A freeze is a run of renders all showing the same value: measured
    // from the first to the last render of the run, so a gap in this
    // thread's scheduling is not mistaken for the playout stalling. At rest
    // (fully concealed, documented behaviour) is not a freeze.
    const bool changed = (r.motor - last).cwiseAbs().maxCoeff() > 1e-7f;
    const bool at_rest = r.motor.isApprox(NeutralMotorVector(), 1e-6f);
    if (changed || at_rest) frozen_since = done;
    log->max_frozen_us = std::max(log->max_frozen_us, done - frozen_since);
    last = r.motor;
    log->max_bundles = std::max(log->max_bundles, rx.pipe->buffered_bundles());
    log->max_frames = std::max(log->max_frames, rx.pipe->buffered_frames());
    log->max_cursor = std::max(log->max_cursor, r.cursor_us);
    if (r.cursor_us >= clean_from) {
      ++log->clean_renders;
      const bool streaming = r.state == PlayoutState::kPlaying && r.stream_weight >= 1.f;
      const Micros last_stall = std::max(last_render_stall, tx.last_capture_stall_us.load());
      if (!streaming && now - last_stall < kStallShadowUs) {
        ++log->stall_concealed_renders;
      } else if (!streaming) {
        ++log->concealed_renders;
      } else if (log->max_stream_error = std::max(log->max_stream_error, StreamError(r));
                 StreamError(r) > bound) {
        ++log->over_bound_renders;
        log->worst_error = std::max(log->worst_error, StreamError(r));
      }
      if (!streaming || StreamError(r) > bound) {
        log->last_inexact_cursor = std::max(log->last_inexact_cursor, r.cursor_us);
      }
    }
  }
}

void RunImpaired(double loss, uint32_t frames_per_bundle, bool codec, uint64_t seed) {
  const float bound = codec ? kCodecErrorBound : kRawErrorBound;
  auto rx = ReceiverNode::Start("127.0.0.1", 0, {}, codec);
  ASSERT_TRUE(rx.ok()) << rx.status().ToString();
  RelayNode relay_node((*rx)->address(), seed);
  ImpairmentRelay& relay = relay_node.relay;
  auto tx = SenderNode::Start(relay.address(), {}, "", frames_per_bundle, codec);
  ASSERT_TRUE(tx.ok()) << tx.status().ToString();
  ASSERT_TRUE(WaitFor([&] { return (*rx)->link->snapshot().state == ReceiverSession::State::kOpen; },
                      std::chrono::seconds(3)));
  RenderLog warm;
  RenderFor(**rx, **tx, std::chrono::milliseconds(1000), INT64_MAX, bound, &warm);

  Impairment imp;
  imp.loss = loss;
  imp.burst_period_us = 1'500'000;
  imp.burst_us = 200'000;
  imp.max_delay_us = 100'000;
  imp.duplicate = 0.15;
  // Explicit reordering on top of the jitter's: a datagram held back longer
  // than the 100 ms between 3-frame packets, so that later ones overtake it.
  imp.reorder = 0.25;
  imp.reorder_delay_us = 150'000;
  relay.SetImpairment(imp);
  RenderLog impaired;
  RenderFor(**rx, **tx, std::chrono::milliseconds(4000), INT64_MAX, bound, &impaired);

  relay.SetImpairment(Impairment{});
  const Micros clean_capture = SteadyClock::Get().NowMicros();
  RenderLog clean;
  RenderFor(**rx, **tx, std::chrono::milliseconds(2500), clean_capture + kIntraPeriodUs, bound, &clean);

  const Counters c = (*rx)->pipe->counters();
  const Counters t = (*rx)->link->snapshot().counters;
  const RelayStats rs = relay.stats();
  std::printf(
      "%s, loss %.0f%%, %u frames/packet: relay fwd %llu drop %llu dup %llu reord %llu | playout %s | delay %lld ms | "
      "render gap max %lld ms, in Render max %lld us, frozen max %lld ms | held max %zu bundles %zu frames | "
      "exact again by cursor +%lld ms after clean (cursor reached +%lld ms)\n",
      codec ? "codec" : "raw", loss * 100, frames_per_bundle, (unsigned long long)rs.forwarded, (unsigned long long)rs.dropped,
      (unsigned long long)rs.duplicated, (unsigned long long)rs.reordered, c.Summary().c_str(),
      (long long)(*rx)->pipe->playout_delay_us() / 1000,
      (long long)std::max({warm.max_render_gap_us, impaired.max_render_gap_us,
                           clean.max_render_gap_us}) / 1000,
      (long long)std::max({warm.max_render_call_us, impaired.max_render_call_us,
                           clean.max_render_call_us}),
      (long long)std::max({warm.max_frozen_us, impaired.max_frozen_us, clean.max_frozen_us}) /
          1000,
      std::max({warm.max_bundles, impaired.max_bundles, clean.max_bundles}),
      std::max({warm.max_frames, impaired.max_frames, clean.max_frames}),
      (long long)(clean.last_inexact_cursor == INT64_MIN
                      ? 0
                      : (clean.last_inexact_cursor - clean_capture) / 1000),
      (long long)(clean.max_cursor - clean_capture) / 1000);

  // The impairment really happened: on the channel, that is, as the loss
  // protection may repair every frame before the playout sees a loss.
  EXPECT_GT(rs.dropped, 0u);
  EXPECT_GT(rs.duplicated, 0u);
  EXPECT_GT(rs.reordered, 0u);
  EXPECT_GT((*rx)->link->snapshot().channel_frames_lost, 0u);
  EXPECT_GT(c.frames_duplicate, 0u);
  EXPECT_EQ(t.rejected_total(), 0u);
  // The playout never stalls.
  for (const RenderLog* l : {&warm, &impaired, &clean}) {
    EXPECT_LE(l->max_render_call_us, kMaxStallUs);
    EXPECT_LE(l->max_frozen_us, kMaxStallUs);
    EXPECT_GT(l->renders, 0);
  }
  // Errors back at the bound within one intra period of the clean stream:
  // every render showing frames captured >= 1 intra period after the
  // impairment ended plays the stream within the quantisation bound. The
  // exception is a render concealing right after this shared machine
  // stalled one of the test's threads by > 50 ms (seen as a late wake-up
  // of the render or capture thread): that is a new impairment, counted
  // and reported, not a leftover of the old one.
  std::printf("after clean + 1 intra period: %d renders, max error %.5f of range (bound %.5f), "
              "%d above bound (worst %.5f), "
              "%d concealing, %d concealing after a machine stall\n",
              clean.clean_renders, clean.max_stream_error, bound, clean.over_bound_renders,
              clean.worst_error,
              clean.concealed_renders, clean.stall_concealed_renders);
  EXPECT_GT(clean.clean_renders, 60);
  EXPECT_EQ(clean.over_bound_renders, 0);
  EXPECT_EQ(clean.concealed_renders, 0);
  EXPECT_GT(clean.max_cursor, clean_capture + kIntraPeriodUs + 500'000);
  // Memory: held bundles and frames stay bounded (well under 1 s + max delay
  // of stream, far under the hard caps).
  for (const RenderLog* l : {&warm, &impaired, &clean}) {
    EXPECT_LE(l->max_bundles, 20u);
    EXPECT_LE(l->max_frames, 60u);
  }
  // The session survived the impairment.
  EXPECT_EQ((*tx)->link->snapshot().counters.sessions_opened, 1u);
}

TEST(ImpairedLoopbackTest, TenPercentLossOneFramePerPacketRawPayload) {
  RunImpaired(0.10, 1, false, 10);
}

TEST(ImpairedLoopbackTest, ThirtyPercentLossThreeFramesPerPacketRawPayload) {
  RunImpaired(0.30, 3, false, 30);
}

// End to end with the motor codec: P-frames after a loss are refused by the
// decoder until the next intra frame, and errors are the quantiser's.
TEST(ImpairedLoopbackTest, TenPercentLossLowLatencyCodec) { RunImpaired(0.10, 1, true, 11); }

TEST(ImpairedLoopbackTest, ThirtyPercentLossBundledCodec) { RunImpaired(0.30, 3, true, 31); }

}  // namespace
}  // namespace mimic::testing
