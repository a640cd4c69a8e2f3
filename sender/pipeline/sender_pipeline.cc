#include "sender/pipeline/sender_pipeline.h"

#include <algorithm>
#include <ctime>
#include <utility>

#include "sender/bitrate/surface_budget.h"

namespace mimic {
namespace {

// This thread's CPU time: what the frame loop itself spent, whatever else
// the machine runs.
double ThreadCpuMicros() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e6 + ts.tv_nsec / 1e3;
}

}  // namespace
namespace {

// `surface`: with the joint surface bound (docs/bitstream.md, "Perceptual
// bound"), which builds the face model's fields (~60 ms): validation
// leaves it out.
MotorCodecConfig CodecConfig(const SenderPipelineOptions& o, bool surface) {
  MotorCodecConfig codec;
  codec.frames_per_bundle = static_cast<int>(o.frames_per_bundle);
  codec.intra_period_frames = static_cast<int>(o.intra_period);
  codec.frame_interval_us = static_cast<uint32_t>(1e6 / o.fps);
  codec.UsePerceptualSteps();
  if (surface) codec.surface = MakeSurfaceBudget();
  return codec;
}

}  // namespace

Status SenderPipeline::Validate(const SenderPipelineOptions& o) {
  if (o.frames_per_bundle < 1 || o.frames_per_bundle > 30) {
    return InvalidArgument("--bundle must be 1..30");
  }
  if (o.intra_period < 1 || o.intra_period > 3600) {
    return InvalidArgument("--intra-period must be 1..3600 frames");
  }
  if (!(o.fps > 0 && o.fps <= 1000)) return InvalidArgument("frame rate must be in (0, 1000]");
  MIMIC_RETURN_IF_ERROR(ValidateFilterOptions(o.smoothing));
  return ValidateConfig(CodecConfig(o, false));
}

StatusOr<std::unique_ptr<SenderPipeline>> SenderPipeline::Create(std::unique_ptr<Tracker> tracker,
                                                                 Mapper mapper,
                                                                 SenderPipelineOptions options,
                                                                 const Clock& clock) {
  MIMIC_CHECK(tracker != nullptr);
  MIMIC_RETURN_IF_ERROR(Validate(options));
  const MotorCodecConfig codec = CodecConfig(options, true);
  return std::unique_ptr<SenderPipeline>(
      new SenderPipeline(std::move(tracker), std::move(mapper), options, codec, clock));
}

SenderPipeline::SenderPipeline(std::unique_ptr<Tracker> tracker, Mapper mapper,
                               SenderPipelineOptions options, const MotorCodecConfig& codec,
                               const Clock& clock)
    : tracker_(std::move(tracker)),
      mapper_(std::move(mapper)),
      options_(options),
      frame_interval_us_(codec.frame_interval_us),
      clock_(clock),
      smoothing_(options.smoothing),
      stream_(std::make_unique<MotorFrameEncoder>(codec), codec.frame_interval_us, options.easing) {
}

void SenderPipeline::AddStage(std::unique_ptr<FrameStage> stage) {
  stream_.AddStage(stage.get());
  stages_.push_back(std::move(stage));
}

StatusOr<SenderFrameReport> SenderPipeline::Process(const Frame& frame,
                                                    uint64_t session_generation) {
  SenderFrameReport report;
  report.index = frames_;
  report.media_s = frames_ / options_.fps;
  const Micros t0 = clock_.NowMicros();
  const double cpu0 = ThreadCpuMicros();
  for (auto& stage : stages_) stage->OnFrame(frame);
  MIMIC_ASSIGN_OR_RETURN(report.state, tracker_->Process(frame));
  for (auto& stage : stages_) {
    MIMIC_RETURN_IF_ERROR(stage->OnTracked(frame, report.state, *tracker_));
  }
  std::optional<MotorVector> mapped;
  if (report.state.confidence >= tracker_->options().lost_threshold) {
    MotorVector y;
    if (mapper_.Map(report.state, &y).ok()) {
      for (auto& stage : stages_) stage->OnMapped(frame, report.state, &y);
      mapped = smoothing_.Filter(y, frame.capture_time);
    }
  }
  report.mapped = mapped.has_value();
  report.step =
      stream_.Push(static_cast<uint32_t>(frames_), frame.capture_time, mapped, session_generation);
  for (auto& stage : stages_) {
    stage->AfterFrame(*tracker_, mapper_);
    report.wait_us += stage->TakeWaitMicros();
  }
  report.analysis_us = std::max<Micros>(0, clock_.NowMicros() - t0 - report.wait_us);
  wait_us_total_ += static_cast<double>(report.wait_us);
  ++frames_;
  if (report.mapped) ++found_;
  analysis_us_total_ += report.analysis_us;
  analysis_cpu_us_total_ += ThreadCpuMicros() - cpu0;
  ++analysis_histogram_[std::min<size_t>(analysis_histogram_.size() - 1,
                                         static_cast<size_t>(report.analysis_us / 10))];
  return report;
}

SenderStats SenderPipeline::stats() const {
  SenderStats s;
  s.frames = frames_;
  s.frames_found = found_;
  s.fps = options_.fps;
  s.analysis_us_total = analysis_us_total_;
  s.analysis_cpu_us_total = analysis_cpu_us_total_;
  s.wait_us_total = wait_us_total_;
  auto percentile = [&](double q) {
    const int64_t want = static_cast<int64_t>(q * static_cast<double>(frames_));
    int64_t seen = 0;
    for (size_t i = 0; i < analysis_histogram_.size(); ++i) {
      seen += analysis_histogram_[i];
      if (seen > want) return 10.0 * static_cast<double>(i) + 5.0;
    }
    return 0.0;
  };
  if (frames_ > 0) {
    s.analysis_p50_us = percentile(0.5);
    s.analysis_p95_us = percentile(0.95);
  }
  s.payload_bytes = stream_.encoder().payload_bytes();
  s.packets = stream_.encoder().bundles();
  return s;
}

}  // namespace mimic
