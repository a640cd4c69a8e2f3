// SenderPipeline on the still-photo actor: a found face is mapped and
// streamed, a face that goes away is lost once and eased out, stages see
// the frames at their points, and the stats count what happened.
#include "sender/pipeline/sender_pipeline.h"

#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "tests/sender/track/still_actor.h"

namespace mimic {
namespace {

using testing::MakeActor;
using testing::Neutral;
using testing::RoiOf;

constexpr int kFaceFrames = 20;

std::unique_ptr<SenderPipeline> MakePipeline(const Clock& clock,
                                             double smoothing = kDefaultSmoothing) {
  TrackerOptions to;
  to.roi = RoiOf(Neutral());
  auto tracker = Tracker::Create(to);
  EXPECT_TRUE(tracker.ok()) << tracker.status().ToString();
  SenderPipelineOptions po;
  po.fps = 30;
  po.frames_per_bundle = 5;
  po.smoothing.strength = smoothing;
  auto pipeline = SenderPipeline::Create(std::move(*tracker), Mapper(), po, clock);
  EXPECT_TRUE(pipeline.ok()) << pipeline.status().ToString();
  return std::move(*pipeline);
}

// A blend stand-in: sets the jaw on every mapped frame, counts the tracked ones.
class OpenJaw final : public FrameStage {
 public:
  Status OnTracked(const Frame&, const PerceptualState&, Tracker&) override {
    ++tracked;
    return Status::Ok();
  }
  void OnMapped(const Frame&, const PerceptualState&, MotorVector* y) override {
    (*y)[kJawOpen] = 0.6f;
    ++mapped;
  }
  int tracked = 0, mapped = 0;
};

TEST(SenderPipelineTest, AFaceThatLeavesIsLostOnceAndTheStatsCountIt) {
  ManualClock clock;
  auto pipeline = MakePipeline(clock);
  auto stage = std::make_unique<OpenJaw>();
  OpenJaw* seen = stage.get();
  pipeline->AddStage(std::move(stage));
  auto actor = MakeActor([](int64_t) { return Neutral(); }, kFaceFrames);
  ASSERT_NE(actor, nullptr);
  std::vector<Frame> frames;
  while (!actor->AtEnd()) frames.push_back(*actor->Next());
  // Then the camera sees an empty grey wall.
  for (int i = 0; i < 40; ++i) {
    Frame f;
    f.grey = cv::Mat(frames[0].grey.size(), CV_8UC1, cv::Scalar(120));
    f.index = kFaceFrames + i;
    frames.push_back(f);
  }
  int lost = 0, bundles = 0, mapped = 0;
  SenderFrameReport last;
  for (size_t i = 0; i < frames.size(); ++i) {
    frames[i].capture_time = static_cast<Micros>(i) * 33'333;
    auto report = pipeline->Process(frames[i], 0);
    ASSERT_TRUE(report.ok()) << report.status().ToString();
    EXPECT_EQ(report->index, static_cast<int64_t>(i));
    EXPECT_EQ(report->step.frame.frame_number, i);
    if (report->mapped) {
      ++mapped;
      EXPECT_EQ(report->step.frame.motor[kJawOpen], 0.6f);
    }
    if (report->step.face_change == FaceChange::kLost) ++lost;
    bundles += static_cast<int>(report->step.bundles.size());
    last = *report;
  }
  EXPECT_GE(mapped, kFaceFrames - 2);  // the locator may need a frame or two
  EXPECT_LE(mapped, kFaceFrames + 5);  // the tracker reports a lost face late
  EXPECT_EQ(lost, 1);
  EXPECT_NEAR(last.step.frame.motor[kJawOpen], NeutralMotorVector()[kJawOpen], 1e-6);
  EXPECT_EQ(seen->tracked, static_cast<int>(frames.size()));
  EXPECT_EQ(seen->mapped, mapped);
  EXPECT_EQ(bundles, static_cast<int>(frames.size()) / 5);
  const SenderStats stats = pipeline->stats();
  EXPECT_EQ(stats.frames, static_cast<int64_t>(frames.size()));
  EXPECT_EQ(stats.frames_found, mapped);
  EXPECT_EQ(stats.packets, bundles);
  EXPECT_DOUBLE_EQ(stats.seconds(), frames.size() / 30.0);
}

// A stage that waits for a worker: 5 ms of the manual clock per mapped
// frame, reported through TakeWaitMicros; it also records the order of
// its hooks.
class Waiter final : public FrameStage {
 public:
  explicit Waiter(ManualClock* clock) : clock_(clock) {}
  void OnFrame(const Frame& frame) override { order += "F" + std::to_string(frame.index); }
  Status OnTracked(const Frame& frame, const PerceptualState&, Tracker&) override {
    order += "T" + std::to_string(frame.index);
    return Status::Ok();
  }
  void OnMapped(const Frame&, const PerceptualState&, MotorVector*) override {
    clock_->Advance(5000);
    waited_ += 5000;
  }
  Micros TakeWaitMicros() override { return std::exchange(waited_, 0); }
  std::string order;

 private:
  ManualClock* clock_;
  Micros waited_ = 0;
};

// What a stage spends blocked on its own worker is waiting, not analysis:
// reported per frame and in the stats, and left out of the analysis time.
// OnFrame sees each frame before the tracker does.
TEST(SenderPipelineTest, AStagesWaitIsReportedApartFromAnalysis) {
  ManualClock clock;
  auto pipeline = MakePipeline(clock);
  auto stage = std::make_unique<Waiter>(&clock);
  Waiter* waiter = stage.get();
  pipeline->AddStage(std::move(stage));
  auto actor = MakeActor([](int64_t) { return Neutral(); }, 3);
  ASSERT_NE(actor, nullptr);
  int mapped = 0;
  while (!actor->AtEnd()) {
    const Frame frame = *actor->Next();
    auto report = pipeline->Process(frame, 0);
    ASSERT_TRUE(report.ok()) << report.status().ToString();
    EXPECT_EQ(report->analysis_us, 0);  // the manual clock moved only while waiting
    EXPECT_EQ(report->wait_us, report->mapped ? 5000 : 0);
    mapped += report->mapped;
  }
  EXPECT_EQ(waiter->order, "F0T0F1T1F2T2");
  const SenderStats stats = pipeline->stats();
  EXPECT_DOUBLE_EQ(stats.analysis_us_total, 0.0);
  EXPECT_DOUBLE_EQ(stats.wait_us_total, 5000.0 * mapped);
  EXPECT_GT(mapped, 0);
}

// Alternates the jaw between two values on mapped frames: tracker jitter.
class JitterJaw final : public FrameStage {
 public:
  void OnMapped(const Frame&, const PerceptualState&, MotorVector* y) override {
    (*y)[kJawOpen] = (n++ % 2) ? 0.32f : 0.28f;
  }
  int n = 0;
};

// --smoothing: what is encoded (and recorded) is the filtered vector; the
// default filters, 0 leaves the mapper's output as it is.
TEST(SenderPipelineTest, SmoothingFiltersWhatIsEncodedAndZeroTurnsItOff) {
  auto actor = MakeActor([](int64_t) { return Neutral(); }, kFaceFrames);
  ASSERT_NE(actor, nullptr);
  std::vector<Frame> frames;
  while (!actor->AtEnd()) frames.push_back(*actor->Next());
  for (double smoothing : {kDefaultSmoothing, 0.0}) {
    ManualClock clock;
    auto pipeline = MakePipeline(clock, smoothing);
    pipeline->AddStage(std::make_unique<JitterJaw>());
    double change = 0;
    int steps = 0;
    float last = -1;
    for (size_t i = 0; i < frames.size(); ++i) {
      frames[i].capture_time = static_cast<Micros>(i) * 33'333;
      auto report = pipeline->Process(frames[i], 0);
      ASSERT_TRUE(report.ok()) << report.status().ToString();
      if (!report->mapped) continue;
      const float jaw = report->step.frame.motor[kJawOpen];
      if (last >= 0) change += std::abs(jaw - last), ++steps;
      last = jaw;
    }
    ASSERT_GT(steps, 10);
    const double mean_change = change / steps;
    if (smoothing == 0) {
      EXPECT_NEAR(mean_change, 0.04, 1e-6) << "unfiltered";
    } else {
      EXPECT_LT(mean_change, 0.03) << "filtered at " << smoothing;
    }
  }
}

TEST(SenderPipelineTest, BadOptionsNameTheirFlag) {
  SenderPipelineOptions o;
  o.frames_per_bundle = 31;
  EXPECT_NE(SenderPipeline::Validate(o).message().find("--bundle"), std::string::npos);
  o = SenderPipelineOptions();
  o.intra_period = 0;
  EXPECT_NE(SenderPipeline::Validate(o).message().find("--intra-period"), std::string::npos);
  o = SenderPipelineOptions();
  o.smoothing.strength = 1.5;
  EXPECT_NE(SenderPipeline::Validate(o).message().find("--smoothing"), std::string::npos);
  EXPECT_TRUE(SenderPipeline::Validate(SenderPipelineOptions()).ok());
}

TEST(SenderStatsTest, TheJsonFileHasTheKeysTheScriptsRead) {
  SenderStats s;
  s.frames = 300;
  s.frames_found = 150;
  s.fps = 30;
  s.analysis_us_total = 300 * 230.0;
  s.wait_us_total = 300 * 9500.0;
  s.payload_bytes = 1000;
  s.packets = 30;
  const std::string json = SenderStatsToJson(s);
  EXPECT_NE(json.find("\"frames\": 300"), std::string::npos) << json;
  EXPECT_NE(json.find("\"seconds\": 10.0"), std::string::npos) << json;
  EXPECT_NE(json.find("\"face_found_fraction\": 0.5"), std::string::npos) << json;
  EXPECT_NE(json.find("\"analysis_ms_per_frame\": 0.23"), std::string::npos) << json;
  EXPECT_NE(json.find("\"payload_kbps\": 0.8"), std::string::npos) << json;
  EXPECT_NE(json.find("\"packets\": 30"), std::string::npos) << json;
  EXPECT_NE(json.find("\"wait_ms_per_frame\": 9.5"), std::string::npos) << json;
}

}  // namespace
}  // namespace mimic
