#include "sender/apps/annotated_output.h"

#include <cstdio>
#include <utility>

#include "sender/viz/annotate.h"

namespace mimic {

AnnotatedOutput::AnnotatedOutput(std::string video, std::string preview_title, double fps,
                                 std::string name, const SenderPipeline* pipeline,
                                 const SenderLink* link)
    : video_(std::move(video)), fps_(fps) {
  if (!preview_title.empty()) {
    preview_ =
        std::make_unique<PreviewWindow>(std::move(preview_title), std::move(name), pipeline, link);
  }
}

StatusOr<std::unique_ptr<Source>> AnnotatedOutput::Prepare(
    StatusOr<std::unique_ptr<Source>> source) const {
  if (source.ok() && preview_) (*source)->KeepColour(true);
  return source;
}

Status AnnotatedOutput::Add(const Frame& frame, const SenderFrameReport& report,
                            const Tracker& tracker) {
  if (preview_) MIMIC_RETURN_IF_ERROR(preview_->Show(frame, report, tracker));
  if (video_.empty()) return Status::Ok();
  const cv::Mat bgr = DrawAnnotations(frame.grey, report.state, tracker, report.step.frame.motor);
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
