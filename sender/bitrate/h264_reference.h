// The H.264 yardstick for mimic-bitrate: encodes a video with libx264
// through the ffmpeg command-line tool (no audio, raw Annex-B stream, so
// the byte count is the video bitstream alone) and measures its bitrate.
//
// Runs ffmpeg/ffprobe as child processes (fork + execvp, no shell); needs
// both on PATH. Thread-safety: reentrant; blocks until ffmpeg finishes.
#pragma once

#include <string>

#include "common/base/status.h"

namespace mimic {

struct H264Reference {
  std::string video;
  int crf = 23;
  std::string preset = "medium";
  double duration_s = 0;
  int64_t bytes = 0;
  double kbps = 0;  // 1000 bit/s
};

StatusOr<H264Reference> EncodeH264Reference(const std::string& video, int crf,
                                            const std::string& preset = "medium");

}  // namespace mimic
