// VideoWriter: writes rendered frames (RgbImage) to a video file by piping
// raw frames into an `ffmpeg` child process (libx264, yuv420p, constant
// frame rate). Keeps OpenCV out of the receiver. Each frame is converted to
// yuv420p here (RgbToYuv420), once: a repeat (Repeat) pipes the converted
// bytes again, so ffmpeg neither converts nor reads an RGB frame for it,
// which halves what a repeat costs at 1920x1080 (CHANGELOG.md). The file
// appears atomically: ffmpeg writes to a temporary name beside the target,
// renamed by Close() only if every frame was accepted and ffmpeg exited 0.
//
// Units: frames per second; frame size in pixels (even sizes; odd ones are
// refused because yuv420p needs them even).
//
// FrameWriter is what FixedRateVideo writes through (VideoWriter, or a
// test's fake): a frame, then as many repeats of it as slots it fills.
//
// Thread-safety: not thread-safe; one owner (FixedRateVideo's writer
// thread, once handed over).
#pragma once

#include <sys/types.h>

#include <memory>
#include <string>
#include <vector>

#include "common/base/status.h"
#include "common/render/image.h"

namespace mimic {

struct VideoWriterOptions {
  int width = 640;
  int height = 480;
  double fps = 30.0;
  int crf = 20;  // x264 constant rate factor: lower = better quality, bigger file
};

// `frame` (width and height even) as yuv420p planes, Y then U then V, with
// the BT.601 limited-range matrix ffmpeg assumes for an untagged stream;
// each chroma sample is the mean of its 2x2 pixels. `out` is resized.
void RgbToYuv420(const RgbImage& frame, std::vector<uint8_t>* out);

class FrameWriter {
 public:
  virtual ~FrameWriter() = default;
  virtual Status Write(const RgbImage& frame) = 0;
  // The last frame written, once more (kInternal before any).
  virtual Status Repeat() = 0;
  // Finishes the file; after it, no more writes.
  virtual Status Close() = 0;
};

class VideoWriter final : public FrameWriter {
 public:
  // kNotFound if ffmpeg is not installed; kInvalidArgument for a bad size
  // or rate; kIoError if the child cannot be started.
  static StatusOr<std::unique_ptr<VideoWriter>> Open(const std::string& path,
                                                     const VideoWriterOptions& options);
  ~VideoWriter() override;  // abandons the file unless Close() succeeded

  // kInvalidArgument if the frame's size differs; kIoError if ffmpeg died.
  Status Write(const RgbImage& frame) override;
  Status Repeat() override;
  // Finishes the file (waits for ffmpeg) and moves it into place.
  Status Close() override;

  int64_t frames_written() const { return frames_; }
  const std::string& path() const { return path_; }

 private:
  VideoWriter() = default;
  void Abandon();
  Status Pipe();  // the converted frame to ffmpeg

  std::vector<uint8_t> yuv_;  // the last frame, converted

  std::string path_, tmp_path_;
  VideoWriterOptions options_;
  int fd_ = -1;
  pid_t child_ = -1;
  int64_t frames_ = 0;
  bool closed_ = false;
};

}  // namespace mimic
