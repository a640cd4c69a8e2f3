// Sender's frame loop on the still-photo actor: which time each frame
// carries into the pipeline and the recording. Not realtime, a file's
// frames keep the video's own spacing however long each takes to process
// (the benchmark recordings are made so); realtime, a frame keeps its
// place on the video's schedule however late the loop releases it, up to
// Sender::kMaxLagUs.
#include "sender/pipeline/sender.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "common/codec/motor_recording.h"
#include "tests/sender/track/still_actor.h"

namespace mimic {
namespace {

using testing::MakeActor;
using testing::Neutral;
using testing::RoiOf;

constexpr int kFrames = 12;
constexpr double kFps = 30;  // the actor's and the pipeline's

std::unique_ptr<SenderPipeline> MakePipeline(const Clock& clock) {
  TrackerOptions to;
  to.roi = RoiOf(Neutral());
  auto tracker = Tracker::Create(to);
  EXPECT_TRUE(tracker.ok()) << tracker.status().ToString();
  SenderPipelineOptions po;
  po.fps = kFps;
  po.frames_per_bundle = 5;
  auto pipeline = SenderPipeline::Create(std::move(*tracker), Mapper(), po, clock);
  EXPECT_TRUE(pipeline.ok()) << pipeline.status().ToString();
  return std::move(*pipeline);
}

// The actor, with each frame taking `spent_us` of the clock to come out:
// the time a decoder and the analysis would take.
class SlowSource final : public Source {
 public:
  SlowSource(std::unique_ptr<Source> inner, ManualClock* clock, Micros spent_us)
      : inner_(std::move(inner)), clock_(clock), spent_us_(spent_us) {}
  StatusOr<Frame> Next() override {
    clock_->Advance(spent_us_);
    return inner_->Next();
  }
  bool AtEnd() const override { return inner_->AtEnd(); }
  const SourceInfo& info() const override { return inner_->info(); }

 private:
  std::unique_ptr<Source> inner_;
  ManualClock* clock_;
  Micros spent_us_;
};

std::unique_ptr<Source> Slow(ManualClock* clock, Micros spent_us) {
  auto actor = MakeActor([](int64_t) { return Neutral(); }, kFrames);
  EXPECT_NE(actor, nullptr);
  return std::make_unique<SlowSource>(std::move(actor), clock, spent_us);
}

Micros VideoTime(int64_t index) {
  return static_cast<Micros>(std::llround(static_cast<double>(index) * 1e6 / kFps));
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) / name).string();
}

MotorRecording RunAndRead(std::unique_ptr<Source> source, ManualClock& clock,
                          SenderOptions options, const std::string& name) {
  auto pipeline = MakePipeline(clock);
  options.record = TempPath(name);
  Sender sender(std::move(source), *pipeline, nullptr, clock, options);
  const std::atomic<bool> stop{false};
  auto stats = sender.Run(stop);
  EXPECT_TRUE(stats.ok()) << stats.status().ToString();
  auto recording = ReadMotorRecording(options.record);
  EXPECT_TRUE(recording.ok()) << recording.status().ToString();
  std::filesystem::remove(options.record);
  return recording.ok() ? std::move(*recording) : MotorRecording{};
}

TEST(SenderTest, NotRealtimeAFilesFramesKeepTheVideosTimesNotTheProcessingTimes) {
  ManualClock clock(5'000'000);
  SenderOptions o;
  o.realtime = false;
  // 3 ms a frame, as the benchmark recordings' runs took, against 33.3 ms
  // between the video's frames.
  const MotorRecording r = RunAndRead(Slow(&clock, 3'000), clock, o, "not_realtime.mimicrec");
  ASSERT_EQ(r.frames.size(), static_cast<size_t>(kFrames));
  for (int i = 0; i < kFrames; ++i) {
    EXPECT_EQ(r.frames[i].capture_time_us, VideoTime(i)) << "frame " << i;
  }
}

TEST(SenderTest, NotRealtimeALoopedFileKeepsItsSpacingAcrossTheRestart) {
  ManualClock clock(5'000'000);
  SenderOptions o;
  o.realtime = false;
  o.loop = true;
  o.reopen = [&clock]() -> StatusOr<std::unique_ptr<Source>> { return Slow(&clock, 3'000); };
  o.max_frames = 2 * kFrames;
  const MotorRecording r = RunAndRead(Slow(&clock, 3'000), clock, o, "loop.mimicrec");
  ASSERT_EQ(r.frames.size(), static_cast<size_t>(2 * kFrames));
  const Micros second_pass = VideoTime(kFrames - 1) + VideoTime(1);
  for (int i = 0; i < kFrames; ++i) {
    EXPECT_EQ(r.frames[kFrames + i].capture_time_us, second_pass + VideoTime(i)) << "frame " << i;
  }
}

TEST(SenderTest, RealtimeALoopBehindItsScheduleKeepsTheVideosTimes) {
  ManualClock clock(5'000'000);
  SenderOptions o;
  o.realtime = true;
  // Each frame comes out 40 ms after the last, later than the video's
  // 33.3 ms (no pacing sleep), 0.11 s behind by the last: the frames keep
  // their places on the video's schedule.
  const MotorRecording r = RunAndRead(Slow(&clock, 40'000), clock, o, "realtime.mimicrec");
  ASSERT_EQ(r.frames.size(), static_cast<size_t>(kFrames));
  for (int i = 0; i < kFrames; ++i) {
    EXPECT_EQ(r.frames[i].capture_time_us, 5'000'000 + VideoTime(i)) << "frame " << i;
  }
}

TEST(SenderTest, RealtimeASourceFarSlowerThanItsRateLagsAtMostTheBound) {
  ManualClock clock(5'000'000);
  SenderOptions o;
  o.realtime = true;
  // 200 ms a frame: the schedule falls 167 ms further behind every frame.
  const MotorRecording r = RunAndRead(Slow(&clock, 200'000), clock, o, "slow.mimicrec");
  ASSERT_EQ(r.frames.size(), static_cast<size_t>(kFrames));
  for (int i = 0; i < kFrames; ++i) {
    const Micros released = 5'000'000 + 200'000 * (i + 1);
    EXPECT_EQ(r.frames[i].capture_time_us,
              std::max(5'000'000 + VideoTime(i), released - Sender::kMaxLagUs))
        << "frame " << i;
  }
  EXPECT_EQ(r.frames.back().capture_time_us - r.frames[kFrames - 2].capture_time_us, 200'000)
      << "past the bound, frames are as far apart as they come";
}

}  // namespace
}  // namespace mimic
