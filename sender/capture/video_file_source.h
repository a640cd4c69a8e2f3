// VideoFileSource: frames of a video file decoded by FFmpeg (through
// cv::VideoCapture's FFmpeg backend), converted to grey. Frame i's capture
// time is i / fps microseconds, fps being the file's own frame rate, so a
// file replays on the same time axis however fast it is decoded.
//
// A file that cannot be opened or decoded is kNotFound / kCorrupt at Open.
// A file that stops decoding before the frame count its container declares
// (a truncated download) is a kCorrupt error from Next() at the point where
// it stops, not a silent early end.
//
// Thread-safety: not thread-safe; one owner.
#pragma once

#include <memory>
#include <string>

#include <opencv2/videoio.hpp>

#include "sender/capture/source.h"

namespace mimic {

class VideoFileSource final : public Source {
 public:
  static StatusOr<std::unique_ptr<VideoFileSource>> Open(const std::string& path);

  StatusOr<Frame> Next() override;
  bool AtEnd() const override { return at_end_; }
  const SourceInfo& info() const override { return info_; }

 private:
  VideoFileSource(cv::VideoCapture capture, SourceInfo info, std::string path);
  // Reads the next frame into pending_ (or notes the end / the truncation).
  void ReadAhead();

  cv::VideoCapture capture_;
  SourceInfo info_;
  std::string path_;
  cv::Mat pending_;  // grey, the frame Next() returns
  bool at_end_ = false;
  Status pending_error_;
  int64_t next_index_ = 0;
  cv::Mat bgr_;
};

}  // namespace mimic
