#include "sender/apps/annotated_output.h"

#include <cstdio>
#include <utility>

#include "sender/viz/annotate.h"

namespace mimic {

AnnotatedOutput::AnnotatedOutput(std::string video, std::string preview_title, std::string name,
                                 const SenderLink* link, SetupOptions* setup)
    : video_(std::move(video)) {
  if (preview_title.empty()) return;
  preview_ = std::make_unique<PreviewWindow>(std::move(preview_title), std::move(name), link);
  setup->keep_colour = true;
  setup->on_calibration_frame = [this](const Frame& f, const CalibrationProgress& p) {
    return preview_->ShowCalibration(f, p);
  };
}

void AnnotatedOutput::Start(double fps, const SenderPipeline& pipeline, const std::string& input,
                            SenderOptions* run) {
  fps_ = fps;
  pipeline_ = &pipeline;
  if (preview_ || !video_.empty()) {
    run->on_frame = [this](const Frame& f, const SenderFrameReport& r) { return Add(f, r); };
  }
  run->reopen = [this, input] { return Prepare(OpenSource(input)); };
}

StatusOr<std::unique_ptr<Source>> AnnotatedOutput::Prepare(
    StatusOr<std::unique_ptr<Source>> source) const {
  if (source.ok() && preview_) (*source)->KeepColour(true);
  return source;
}

Status AnnotatedOutput::Add(const Frame& frame, const SenderFrameReport& report) {
  if (preview_) MIMIC_RETURN_IF_ERROR(preview_->Show(frame, report, *pipeline_));
  if (video_.empty()) return Status::Ok();
  const cv::Mat bgr =
      DrawAnnotations(frame.grey, report.state, pipeline_->tracker(), report.step.frame.motor);
  if (!writer_.isOpened()) {
    writer_.open(video_ + ".tmp.avi", cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps_,
                 bgr.size());
    if (!writer_.isOpened()) return IoError(video_ + ": cannot open video writer");
  }
  writer_.write(bgr);
  return Status::Ok();
}

Status AnnotatedOutput::Close() {
  if (!writer_.isOpened()) return Status::Ok();
  writer_.release();
  if (std::rename((video_ + ".tmp.avi").c_str(), video_.c_str()) != 0) {
    return IoError(video_ + ": rename failed");
  }
  return Status::Ok();
}

}  // namespace mimic
