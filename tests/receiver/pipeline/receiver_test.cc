// The receiver's loop without GL or network: a recording replayed through
// Receiver into a NullSink or a sink that records what it was shown.
#include "receiver/pipeline/receiver.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include "receiver/pipeline/recording_source.h"

namespace mimic {
namespace {

constexpr Micros kFrameUs = 33'333;

MotorRecording Jaw(int frames) {
  MotorRecording rec;
  for (int n = 0; n < frames; ++n) {
    MotorVector y = NeutralMotorVector();
    y[kJawOpen] = static_cast<float>(0.5 + 0.45 * std::sin(0.2 * n));
    rec.frames.push_back({static_cast<uint32_t>(n), 1'000'000 + n * kFrameUs, y});
  }
  return rec;
}

// The jaw opening steadily from 0.05 to 0.95: any two renders far apart
// see a wide swing, however few a slow build manages.
MotorRecording JawRamp(int frames) {
  MotorRecording rec;
  for (int n = 0; n < frames; ++n) {
    MotorVector y = NeutralMotorVector();
    y[kJawOpen] = static_cast<float>(0.05 + 0.9 * n / (frames - 1));
    rec.frames.push_back({static_cast<uint32_t>(n), 1'000'000 + n * kFrameUs, y});
  }
  return rec;
}

// Remembers every frame's slot and takes `delay` to show each.
class SlowSink final : public FrameSink {
 public:
  explicit SlowSink(std::chrono::milliseconds delay) : delay_(delay) {}
  Status Show(const FaceFrame& f) override {
    slots.push_back(f.slot_us);
    std::this_thread::sleep_for(delay_);
    return Status::Ok();
  }
  std::vector<Micros> slots;

 private:
  std::chrono::milliseconds delay_;
};

TEST(ReceiverTest, AReplayPlaysToTheEndThroughTheNullSink) {
  const Clock& clock = SteadyClock::Get();
  auto source = RecordingSource::Create(JawRamp(80), 1.0);
  ASSERT_TRUE(source.ok());
  NullSink sink;
  int running_stats = 0;
  ReceiverOptions o{.fps = 60, .stats_every_us = 50'000};
  o.on_stats = [&](const ReceiverStats& s) {
    EXPECT_FALSE(s.final);
    ++running_stats;
  };
  Receiver receiver(**source, sink, clock, o);
  const std::atomic<bool> stop{false};
  const auto stats = receiver.Run(stop);
  ASSERT_TRUE(stats.ok()) << stats.status().ToString();
  EXPECT_TRUE(stats->final);
  EXPECT_EQ(stats->frames_received, 80u) << "the replay ran to its last frame";
  EXPECT_EQ(stats->frames_rendered, sink.frames());
  EXPECT_GE(sink.frames(), 2) << "renders while the replay runs (few under ASan on a busy machine)";
  EXPECT_GT(stats->muscle_range, 0.5) << "the jaw's opening reached the face";
  EXPECT_EQ(stats->latency_samples, 0u) << "a replay has no capture-to-render latency";
  EXPECT_DOUBLE_EQ(stats->video_start_frame, 0) << "a replay starts at its first frame";
  EXPECT_GE(running_stats, 1);
}

TEST(ReceiverTest, ASlowSinkGetsTheTicksItCanTakeAndTheClockKeepsRealTime) {
  const Clock& clock = SteadyClock::Get();
  auto source = RecordingSource::Create(Jaw(300), 1.0);
  ASSERT_TRUE(source.ok());
  SlowSink sink(std::chrono::milliseconds(70));  // three 30 fps periods and a bit
  // Long enough for four renders where each tick's physics is slow too:
  // under ASan the physics runs 3-4 times slower than real time, so a
  // render steps RenderClock::kMaxCatchUpS and takes most of a second.
  ReceiverOptions o{.fps = 30, .duration_s = 3.0};
  Receiver receiver(**source, sink, clock, o);
  const std::atomic<bool> stop{false};
  ASSERT_TRUE(receiver.Run(stop).ok());
  ASSERT_GE(sink.slots.size(), 4u);
  const Micros period = static_cast<Micros>(1e6 / 30);
  for (size_t i = 1; i < sink.slots.size(); ++i) {
    const Micros gap = sink.slots[i] - sink.slots[i - 1];
    EXPECT_EQ(gap % period, 0) << "slots stay on the tick grid";
    EXPECT_GE(gap, 2 * period) << "ticks that passed during a slow render are skipped";
  }
  // The slots span the time that passed, not renders × period.
  const Micros span = sink.slots.back() - sink.slots.front();
  EXPECT_GT(span, static_cast<Micros>(sink.slots.size() - 1) * period);
}

// Remembers every frame's slot and jaw.
class RecordingSink final : public FrameSink {
 public:
  Status Show(const FaceFrame& f) override {
    slots.push_back(f.slot_us);
    jaw.push_back(f.motor[kJawOpen]);
    if (f.video_us >= 0) video.push_back(f.video_us);
    return Status::Ok();
  }
  std::vector<Micros> slots;
  std::vector<float> jaw;
  std::vector<Micros> video;  // the places of the renders on a video's axis
};

// An offline replay (mimic-recv --offline) renders every tick once, however
// slow the render, and the same frames on every run; it takes none of the
// replay's real time.
TEST(ReceiverTest, AnOfflineReplayRendersEveryTickOnceAndTheSameEveryRun) {
  std::vector<RecordingSink> runs(2);
  for (RecordingSink& sink : runs) {
    auto source = RecordingSource::Create(JawRamp(90), 1.0);  // 3 s at 30 fps
    ASSERT_TRUE(source.ok());
    ManualClock clock(5'000'000);
    ReceiverOptions o{.fps = 30};
    o.offline_clock = &clock;
    Receiver receiver(**source, sink, clock, o);
    const std::atomic<bool> stop{false};
    ASSERT_TRUE(receiver.Run(stop).ok());
    // The loop moved the clock itself, tick by tick (had it waited for the
    // replay's time on this clock, nothing would have moved it: a hang).
    EXPECT_GE(clock.NowMicros(), 5'000'000 + 88 * static_cast<Micros>(1e6 / 30))
        << "the offline clock did not follow the ticks";
  }
  const Micros period = static_cast<Micros>(1e6 / 30);
  ASSERT_GE(runs[0].slots.size(), 89u);
  for (size_t i = 1; i < runs[0].slots.size(); ++i) {
    EXPECT_EQ(runs[0].slots[i] - runs[0].slots[i - 1], period) << "a tick skipped at " << i;
  }
  EXPECT_EQ(runs[0].slots, runs[1].slots);
  EXPECT_EQ(runs[0].jaw, runs[1].jaw);
  EXPECT_GT(runs[0].jaw.back() - runs[0].jaw.front(), 0.8f) << "the ramp played";
}

// A video of the far face stands on the recording's capture times: its
// first place is an instant of the recording and the places step as the
// instants shown do, one frame interval a tick at 1x.
TEST(ReceiverTest, AVideosPlacesAreTheRecordingsInstantsShown) {
  auto source = RecordingSource::Create(JawRamp(90), 1.0);
  ASSERT_TRUE(source.ok());
  ManualClock clock(5'000'000);
  ReceiverOptions o{.fps = 30};
  o.offline_clock = &clock;
  RecordingSink sink;
  Receiver receiver(**source, sink, clock, o);
  const std::atomic<bool> stop{false};
  ASSERT_TRUE(receiver.Run(stop).ok());
  ASSERT_GE(sink.video.size(), 80u);
  EXPECT_GE(sink.video.front(), 1'000'000);
  EXPECT_LE(sink.video.front(), 1'000'000 + 4 * kFrameUs);
  for (size_t i = 1; i + 1 < sink.video.size(); ++i) {
    EXPECT_NEAR(sink.video[i] - sink.video[i - 1], kFrameUs, 2) << "render " << i;
  }
}

TEST(ReceiverTest, StopEndsTheLoopAndSinkErrorsAreReturned) {
  const Clock& clock = SteadyClock::Get();
  auto source = RecordingSource::Create(Jaw(300), 1.0);
  ASSERT_TRUE(source.ok());
  NullSink sink;
  const std::atomic<bool> stop{true};
  Receiver stopped(**source, sink, clock, {});
  const auto stats = stopped.Run(stop);
  ASSERT_TRUE(stats.ok());
  EXPECT_EQ(stats->frames_rendered, 0);

  class FailingSink final : public FrameSink {
    Status Show(const FaceFrame&) override { return IoError("disk full"); }
  } failing;
  const std::atomic<bool> go{false};
  Receiver receiver(**source, failing, clock, {});
  EXPECT_EQ(receiver.Run(go).status().code(), StatusCode::kIoError);
}

// A live source whose frames stop coming `play_us` after the first render
// (and at least two renders in) while the session stays open: the
// playout holds, then eases (the forged-frame freeze). Timed from the
// first render, not from construction: under ASan at load 11 setting up
// the loop took longer than the whole playing part.
class FreezingSource final : public BundleSource {
 public:
  explicit FreezingSource(Micros play_us) : play_us_(play_us) {}
  RenderedFrame Render(Micros now) override {
    RenderedFrame f;
    if (start_ < 0) start_ = now;
    if (++renders_ <= 2 || now - start_ < play_us_) {
      f.state = PlayoutState::kPlaying;
      f.frame_b = static_cast<uint32_t>(renders_);
    } else {
      f.state = now - start_ < play_us_ + 100'000 ? PlayoutState::kHolding : PlayoutState::kEasing;
    }
    return f;
  }
  bool Finished() const override { return false; }
  void WaitForData(Micros deadline, const Clock& clock) override {
    const Micros now = clock.NowMicros();
    if (deadline > now) std::this_thread::sleep_for(std::chrono::microseconds(deadline - now));
  }
  Counters counters() const override { return {}; }
  std::string StatusLine() const override { return "freezing"; }

 private:
  Micros start_ = -1;
  Micros play_us_;
  int renders_ = 0;
};

// Issue 16: a 25 s freeze was reported as a 187 ms longest wait, because a
// wait was recorded only when frames played again.
TEST(ReceiverTest, TheLongestWaitCountsAFreezeWhileItLasts) {
  const Clock& clock = SteadyClock::Get();
  FreezingSource source(200'000);
  NullSink sink;
  ReceiverOptions o{.fps = 60, .duration_s = 2.0};
  Receiver receiver(source, sink, clock, o);
  const std::atomic<bool> stop{false};
  const auto stats = receiver.Run(stop);
  ASSERT_TRUE(stats.ok()) << stats.status().ToString();
  // Frozen from 0.2 s (or the second render: 0.6 s under ASan) to the end
  // at 2.0 s; the loop's last tick may overrun the end under a sanitizer
  // or load, so the upper bound is the run's own length: it rules out a
  // runaway count.
  EXPECT_GE(stats->max_frame_gap_ms, 700.0);
  EXPECT_LE(stats->max_frame_gap_ms, stats->seconds * 1000.0);
}

TEST(ReceiverTest, OptionsOutOfRangeAreRefused) {
  EXPECT_FALSE(Receiver::Validate({.fps = 0}).ok());
  EXPECT_FALSE(Receiver::Validate({.fps = 500}).ok());
  EXPECT_FALSE(Receiver::Validate({.latest_playout = false, .render_on_arrival = true}).ok());
  EXPECT_TRUE(Receiver::Validate({.fps = 24}).ok());
  ManualClock clock;
  ReceiverOptions offline{.latest_playout = true, .render_on_arrival = true};
  offline.offline_clock = &clock;
  EXPECT_FALSE(Receiver::Validate(offline).ok()) << "offline renders at a fixed rate";
}

}  // namespace
}  // namespace mimic
