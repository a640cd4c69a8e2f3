// AnnotatedOutput: mimic-send's pictures of what it sees
// (DrawAnnotations, annotate.h) — the --preview window and the
// --annotated-video file (MJPEG .avi, written to FILE.tmp.avi and renamed
// on Close).
//
// Thread-safety: not thread-safe; the frame loop's thread (the preview
// window's event loop runs there).
#pragma once

#include <string>

#include <opencv2/videoio.hpp>

#include "sender/pipeline/sender_pipeline.h"

namespace mimic {

class AnnotatedOutput {
 public:
  // `video` empty: no file; `preview_title` empty: no window.
  AnnotatedOutput(std::string video, std::string preview_title, double fps);

  bool active() const { return !video_.empty() || !title_.empty(); }
  // kIoError when the video writer cannot open.
  Status Add(const Frame& frame, const SenderFrameReport& report, const Tracker& tracker);
  Status Close();

 private:
  std::string video_, title_;
  double fps_;
  cv::VideoWriter writer_;
};

}  // namespace mimic
