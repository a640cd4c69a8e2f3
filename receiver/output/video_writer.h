// VideoWriter: writes rendered frames (RgbImage) to a video file by piping
// raw RGB into an `ffmpeg` child process (libx264, yuv420p, constant frame
// rate). Keeps OpenCV out of the receiver. The file appears atomically: ffmpeg
// writes to a temporary name beside the target, renamed by Close() only if
// every frame was accepted and ffmpeg exited 0.
//
// Units: frames per second; frame size in pixels (even sizes; odd ones are
// refused because yuv420p needs them even).
//
// Thread-safety: not thread-safe; one owner.
#pragma once

#include <sys/types.h>

#include <memory>
#include <string>

#include "common/base/status.h"
#include "common/render/image.h"

namespace mimic {

struct VideoWriterOptions {
  int width = 640;
  int height = 480;
  double fps = 30.0;
  int crf = 20;  // x264 constant rate factor: lower = better quality, bigger file
};

class VideoWriter {
 public:
  // kNotFound if ffmpeg is not installed; kInvalidArgument for a bad size
  // or rate; kIoError if the child cannot be started.
  static StatusOr<std::unique_ptr<VideoWriter>> Open(const std::string& path,
                                                     const VideoWriterOptions& options);
  ~VideoWriter();  // abandons the file unless Close() succeeded

  // kInvalidArgument if the frame's size differs; kIoError if ffmpeg died.
  Status Write(const RgbImage& frame);
  // Finishes the file (waits for ffmpeg) and moves it into place.
  Status Close();

  int64_t frames_written() const { return frames_; }
  const std::string& path() const { return path_; }

 private:
  VideoWriter() = default;
  void Abandon();

  std::string path_, tmp_path_;
  VideoWriterOptions options_;
  int fd_ = -1;
  pid_t child_ = -1;
  int64_t frames_ = 0;
  bool closed_ = false;
};

}  // namespace mimic
