// VoiceEncoder: captured samples in, coded frames out (voice, issue 19).
// Cuts any run of samples into the mode's frames, codes each, numbers them
// (+1 a frame) and stamps each with the capture time of its first sample:
//     t(sample i of a Push) = capture_time_us + i · 10^6 / sample_rate,
// so the face and the voice share the sender's one clock.
//
// Thread-safety: none; one instance per audio thread.
#pragma once

#include <memory>
#include <vector>

#include "common/audio/audio_types.h"
#include "common/audio/speech_codec.h"

namespace mimic {

class VoiceEncoder {
 public:
  // See CreateSpeechEncoder for the arguments and errors.
  static StatusOr<std::unique_ptr<VoiceEncoder>> Create(AudioMode mode, int opus_bps = 12000);

  // `n` samples at the mode's rate, the first captured at capture_time_us.
  // Returns one single-frame EncodedAudio per completed frame.
  std::vector<EncodedAudio> Push(const int16_t* pcm, size_t n, Micros capture_time_us);

  AudioMode mode() const { return mode_; }
  uint64_t frames_encoded() const { return next_frame_; }

 private:
  VoiceEncoder(AudioMode mode, std::unique_ptr<SpeechEncoder> encoder);

  AudioMode mode_;
  std::unique_ptr<SpeechEncoder> encoder_;
  int rate_;
  std::vector<int16_t> pending_;
  Micros pending_time_ = 0;  // capture time of pending_[0]
  uint32_t next_frame_ = 0;
};

}  // namespace mimic
