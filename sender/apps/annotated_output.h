// AnnotatedOutput: mimic-send's pictures of what it sees — the --preview
// window (PreviewWindow: the product's own, GLFW; from the calibration's
// first frame on) and the --annotated-video file (DrawAnnotations,
// annotate.h; MJPEG .avi, written to FILE.tmp.avi and renamed on Close).
//
// Thread-safety: not thread-safe; the frame loop's thread (the preview
// window's event loop runs there; it must be the main thread).
#pragma once

#include <memory>
#include <string>

#include <opencv2/videoio.hpp>

#include "sender/apps/preview_window.h"
#include "sender/capture/source.h"
#include "sender/pipeline/sender.h"
#include "sender/setup/sender_setup.h"

namespace mimic {

class AnnotatedOutput {
 public:
  // `video` empty: no file; `preview_title` empty: no window. The preview's
  // strip reads `link`'s state (may be null). With a preview, `setup`
  // (which must outlive this) is asked for colour frames and shows each
  // calibration frame in the window.
  AnnotatedOutput(std::string video, std::string preview_title, std::string name,
                  const SenderLink* link, SetupOptions* setup);

  // Before streaming: `run` gets the frame hook (when there is something
  // to draw) and a `reopen` of `input` that keeps the colour.
  void Start(double fps, const SenderPipeline& pipeline, const std::string& input,
             SenderOptions* run);
  // The source to stream from, asked for colour when there is a preview.
  StatusOr<std::unique_ptr<Source>> Prepare(StatusOr<std::unique_ptr<Source>> source) const;
  // kIoError when the video writer cannot open; the preview's errors.
  Status Add(const Frame& frame, const SenderFrameReport& report);
  Status Close();

 private:
  std::string video_;
  double fps_ = 30.0;
  const SenderPipeline* pipeline_ = nullptr;
  std::unique_ptr<PreviewWindow> preview_;
  cv::VideoWriter writer_;
};

}  // namespace mimic
