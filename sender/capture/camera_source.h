// CameraSource: a live camera through cv::VideoCapture's V4L2 backend, by
// index (0 = /dev/video0) or device path. Frames are converted to grey and
// stamped with the clock's time when the grab returned. A camera never
// reaches the end of stream; a failed grab is a kUnavailable error.
//
// Thread-safety: not thread-safe; one owner.
#pragma once

#include <memory>
#include <string>

#include <opencv2/videoio.hpp>

#include "common/base/clock.h"
#include "sender/capture/source.h"

namespace mimic {

struct CameraOptions {
  int width = 320;  // requested capture size; the driver may pick another
  int height = 240;
  double fps = 30.0;
};

class CameraSource final : public Source {
 public:
  // `device` is "N" or "/dev/videoN". Missing or unopenable device →
  // kNotFound / kUnavailable naming the device.
  static StatusOr<std::unique_ptr<CameraSource>> Open(const std::string& device,
                                                      const CameraOptions& options = {},
                                                      const Clock* clock = nullptr);

  StatusOr<Frame> Next() override;
  bool AtEnd() const override { return false; }
  const SourceInfo& info() const override { return info_; }

 private:
  CameraSource(cv::VideoCapture capture, SourceInfo info, const Clock* clock);

  cv::VideoCapture capture_;
  SourceInfo info_;
  const Clock* clock_;
  int64_t next_index_ = 0;
  cv::Mat bgr_;
};

}  // namespace mimic
