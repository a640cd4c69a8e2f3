// AnnotatedOutput: mimic-send's pictures of what it sees — the --preview
// window (PreviewWindow: the product's own, GLFW) and the --annotated-video
// file (DrawAnnotations, annotate.h; MJPEG .avi, written to FILE.tmp.avi
// and renamed on Close).
//
// Thread-safety: not thread-safe; the frame loop's thread (the preview
// window's event loop runs there; it must be the main thread).
#pragma once

#include <memory>
#include <string>

#include <opencv2/videoio.hpp>

#include "sender/apps/preview_window.h"
#include "sender/capture/source.h"
#include "sender/pipeline/sender_pipeline.h"

namespace mimic {

class AnnotatedOutput {
 public:
  // `video` empty: no file; `preview_title` empty: no window. The preview's
  // status strip reads `pipeline`'s totals and `link`'s state (may be null).
  AnnotatedOutput(std::string video, std::string preview_title, double fps, std::string name,
                  const SenderPipeline* pipeline, const SenderLink* link);

  bool active() const { return !video_.empty() || preview_; }
  // A preview shows the source's colour: asks `source` for it.
  StatusOr<std::unique_ptr<Source>> Prepare(StatusOr<std::unique_ptr<Source>> source) const;
  // kIoError when the video writer cannot open; the preview's errors.
  Status Add(const Frame& frame, const SenderFrameReport& report, const Tracker& tracker);
  Status Close();

 private:
  std::string video_;
  double fps_;
  std::unique_ptr<PreviewWindow> preview_;
  cv::VideoWriter writer_;
};

}  // namespace mimic
