#include "sender/apps/annotated_output.h"

#include <cstdio>
#include <utility>

#include <opencv2/highgui.hpp>

#include "sender/viz/annotate.h"

namespace mimic {

AnnotatedOutput::AnnotatedOutput(std::string video, std::string preview_title, double fps)
    : video_(std::move(video)), title_(std::move(preview_title)), fps_(fps) {}

Status AnnotatedOutput::Add(const Frame& frame, const SenderFrameReport& report,
                            const Tracker& tracker) {
  if (!active()) return Status::Ok();
  const cv::Mat bgr = DrawAnnotations(frame.grey, report.state, tracker, report.step.frame.motor);
  if (!title_.empty()) {
    cv::imshow(title_, bgr);
    // Also runs the window's event loop; the key is not used.
    cv::waitKey(1);
  }
  if (video_.empty()) return Status::Ok();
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
