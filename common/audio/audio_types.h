// Plain values between the audio source, the speech codec, the session and
// the audio playout. No behaviour here.
//
// Samples are signed 16-bit mono; times are microseconds on the sender's
// monotonic clock (Micros), the same clock as the face's capture times, so
// the receiver can play both from one playout clock.
// Thread-safety: values.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/base/clock.h"

namespace mimic {

struct PcmAudio {
  int sample_rate = 0;  // Hz
  std::vector<int16_t> samples;
};

// Consecutive coded speech frames of one mode: what one AudioFrames block
// on the wire carries. `payload` is the frames packed by PackAudioFrames
// (speech_codec.h).
struct EncodedAudio {
  uint32_t first_frame = 0;      // +1 per codec frame, wraps at 2^32
  uint32_t frame_count = 0;
  Micros capture_time_us = 0;    // of the first frame's first sample
  std::string payload;
};

}  // namespace mimic
