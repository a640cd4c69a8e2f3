// PreviewWindow: mimic-send's --preview — a GLFW window (ImageWindow) that
// shows PreviewScreen's picture of each frame: while a label-free
// calibration records, its progress; then each streamed frame, with the
// rates in its status strip measured over the last second and the link's
// state read from the SenderLink. Closing the window (Esc, Q, its close
// button) hides the preview; the stream goes on.
//
// Thread-safety: not thread-safe; the frame loop's thread, which must be
// the main thread (GLFW).
#pragma once

#include <memory>
#include <string>

#include "common/render/image_window.h"
#include "common/transport/links.h"
#include "sender/apps/preview_screen.h"
#include "sender/pipeline/sender_pipeline.h"
#include "sender/setup/sender_setup.h"

namespace mimic {

class PreviewWindow {
 public:
  // `link` may be null (no peer); not owned.
  PreviewWindow(std::string title, std::string name, const SenderLink* link);

  // The window opens on the first frame either shows (kUnavailable without
  // a display; font errors).
  Status ShowCalibration(const Frame& frame, const CalibrationProgress& progress);
  // `pipeline`'s running totals give the strip's rates.
  Status Show(const Frame& frame, const SenderFrameReport& report, const SenderPipeline& pipeline);

  // The link's state for the strip; `was_connected`: a session had been
  // open before (so connecting again is reconnecting).
  static PreviewStatus LinkStatus(const SenderLink::Snapshot& snapshot, bool was_connected);

 private:
  Status Present(const RgbImage& picture);
  void ReadLink();
  // The frame's picture: colour when the source gave it, else grey.
  static const cv::Mat& Picture(const Frame& frame);

  std::string title_;
  const SenderLink* link_;
  std::unique_ptr<PreviewScreen> screen_;
  std::unique_ptr<ImageWindow> window_;
  bool closed_ = false, was_connected_ = false;
  PreviewStatus status_;
  // The rates' window: start time, frames, bytes and packets then.
  Micros window_start_ = -1;
  int64_t window_frames_ = 0, window_bytes_ = 0, window_packets_ = 0;
  double window_analysis_us_ = 0;
};

}  // namespace mimic
