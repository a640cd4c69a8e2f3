// MuxVoiceIntoVideo: puts the received voice (a VoiceOutput WAV) into the
// receiver's --out-video as its sound track, so the far face is seen and
// heard together. `audio_offset_s` is when the WAV's first sample plays on
// the video's time axis (the WAV's play time − the video's slot 0;
// negative: the speech began before the first frame, and is cut there). The
// video stream is copied, the audio coded as AAC by an `ffmpeg` child; the
// file is replaced atomically (a temporary beside it, renamed on success).
//
// kNotFound without ffmpeg; kIoError when it fails (the video is then left
// as it was). Thread-safety: a free function; blocks until ffmpeg ends.
#pragma once

#include <string>

#include "common/base/status.h"

namespace mimic {

Status MuxVoiceIntoVideo(const std::string& video, const std::string& wav, double audio_offset_s);

}  // namespace mimic
