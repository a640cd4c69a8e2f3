#include "common/audio/voice_encoder.h"

namespace mimic {

StatusOr<std::unique_ptr<VoiceEncoder>> VoiceEncoder::Create(AudioMode mode, int opus_bps) {
  MIMIC_ASSIGN_OR_RETURN(auto encoder, CreateSpeechEncoder(mode, opus_bps));
  return std::unique_ptr<VoiceEncoder>(new VoiceEncoder(mode, std::move(encoder)));
}

VoiceEncoder::VoiceEncoder(AudioMode mode, std::unique_ptr<SpeechEncoder> encoder)
    : mode_(mode), encoder_(std::move(encoder)), rate_(GetAudioModeInfo(mode).sample_rate) {}

std::vector<EncodedAudio> VoiceEncoder::Push(const int16_t* pcm, size_t n,
                                             Micros capture_time_us) {
  const size_t frame = GetAudioModeInfo(mode_).frame_samples;
  // The pending samples' time follows from the newest push, so a capture
  // clock that drifts against ours is corrected at every push.
  pending_time_ = capture_time_us - static_cast<Micros>(pending_.size()) * 1'000'000 / rate_;
  pending_.insert(pending_.end(), pcm, pcm + n);
  std::vector<EncodedAudio> out;
  size_t at = 0;
  for (; at + frame <= pending_.size(); at += frame) {
    EncodedAudio a;
    a.first_frame = next_frame_++;
    a.frame_count = 1;
    a.capture_time_us = pending_time_ + static_cast<Micros>(at) * 1'000'000 / rate_;
    a.payload = PackAudioFrames(mode_, {encoder_->Encode(pending_.data() + at)});
    out.push_back(std::move(a));
  }
  pending_time_ += static_cast<Micros>(at) * 1'000'000 / rate_;
  pending_.erase(pending_.begin(), pending_.begin() + at);
  return out;
}

}  // namespace mimic
