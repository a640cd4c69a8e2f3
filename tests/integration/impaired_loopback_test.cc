// Real sockets on loopback through an impairment relay: loss, 200 ms bursts,
// 0-100 ms jitter (reordering) and duplication. The render loop runs at
// 60 Hz on this thread while sender and receiver run on their own io
// threads, as in the apps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "tests/integration/impairment_relay.h"
#include "tests/integration/loopback_harness.h"

namespace mimic::testing {
namespace {

// The raw test payload is exact, so the quantisation bound is float rounding
// in the interpolation.
constexpr float kErrorBound = 1e-5f;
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
};

float StreamError(const RenderedFrame& r) {
  const MotorVector a = Truth(r.frame_a);
  const MotorVector b = Truth(r.frame_b);
  const MotorVector want = a + (b - a) * r.alpha;
  return (r.motor - want).cwiseAbs().maxCoeff();
}

// Renders at 60 Hz for `duration`; inexact renders at cursor ≥ clean_from
// are recorded in last_inexact_cursor.
void RenderFor(ReceiverNode& rx, std::chrono::milliseconds duration, Micros clean_from,
               RenderLog* log) {
  const auto period = std::chrono::microseconds(16'667);
  auto next = std::chrono::steady_clock::now();
  const auto end = next + duration;
  Micros last_wall = SteadyClock::Get().NowMicros();
  Micros frozen_since = last_wall;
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
      const bool exact = r.state == PlayoutState::kPlaying && r.stream_weight >= 1.f &&
                         StreamError(r) <= kErrorBound;
      if (!exact) log->last_inexact_cursor = std::max(log->last_inexact_cursor, r.cursor_us);
    }
  }
}

void RunImpaired(double loss, uint32_t frames_per_bundle, uint64_t seed) {
  auto rx = ReceiverNode::Start("127.0.0.1", 0);
  ASSERT_TRUE(rx.ok()) << rx.status().ToString();
  ImpairmentRelay relay((*rx)->address(), seed);
  auto tx = SenderNode::Start(relay.address(), {}, "", frames_per_bundle);
  ASSERT_TRUE(tx.ok()) << tx.status().ToString();
  ASSERT_TRUE(WaitFor([&] { return (*rx)->link->snapshot().state == ReceiverSession::State::kOpen; },
                      std::chrono::seconds(3)));
  RenderLog warm;
  RenderFor(**rx, std::chrono::milliseconds(1000), INT64_MAX, &warm);

  Impairment imp;
  imp.loss = loss;
  imp.burst_period_us = 1'500'000;
  imp.burst_us = 200'000;
  imp.max_delay_us = 100'000;
  imp.duplicate = 0.10;
  relay.SetImpairment(imp);
  RenderLog impaired;
  RenderFor(**rx, std::chrono::milliseconds(4000), INT64_MAX, &impaired);

  relay.SetImpairment(Impairment{});
  const Micros clean_capture = SteadyClock::Get().NowMicros();
  RenderLog clean;
  RenderFor(**rx, std::chrono::milliseconds(2500), clean_capture + kIntraPeriodUs, &clean);

  const Counters c = (*rx)->pipe->counters();
  const Counters t = (*rx)->link->snapshot().counters;
  const RelayStats rs = relay.stats();
  std::printf(
      "loss %.0f%%, %u frames/packet: relay fwd %llu drop %llu dup %llu reord %llu | playout %s | delay %lld ms | "
      "render gap max %lld ms, in Render max %lld us, frozen max %lld ms | held max %zu bundles %zu frames | "
      "exact again by cursor +%lld ms after clean (cursor reached +%lld ms)\n",
      loss * 100, frames_per_bundle, (unsigned long long)rs.forwarded, (unsigned long long)rs.dropped,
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

  // The impairment really happened.
  EXPECT_GT(rs.dropped, 0u);
  EXPECT_GT(rs.duplicated, 0u);
  EXPECT_GT(c.frames_lost, 0u);
  EXPECT_GT(c.frames_duplicate, 0u);
  EXPECT_EQ(t.rejected_total(), 0u);
  // The playout never stalls.
  for (const RenderLog* l : {&warm, &impaired, &clean}) {
    EXPECT_LE(l->max_render_call_us, kMaxStallUs);
    EXPECT_LE(l->max_frozen_us, kMaxStallUs);
    EXPECT_GT(l->renders, 0);
  }
  // Errors back at the bound within one intra period of the clean stream:
  // every render showing frames captured ≥ 1 intra period after the
  // impairment ended is exact, and the clean phase got that far.
  EXPECT_EQ(clean.last_inexact_cursor, INT64_MIN)
      << "inexact at cursor +" << (clean.last_inexact_cursor - clean_capture) / 1000 << " ms";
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

TEST(ImpairedLoopbackTest, TenPercentLossWithBurstsJitterAndDuplicates) { RunImpaired(0.10, 1, 10); }

TEST(ImpairedLoopbackTest, ThirtyPercentLossWithBurstsJitterAndDuplicates) {
  RunImpaired(0.30, 3, 30);
}

}  // namespace
}  // namespace mimic::testing
