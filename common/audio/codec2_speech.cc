// Codec2 behind SpeechEncoder/SpeechDecoder (speech_codec.h).
#include <codec2/codec2.h>

#include <algorithm>

#include "common/audio/speech_codec_impl.h"

namespace mimic {
namespace {

int Codec2Mode(AudioMode mode) {
  switch (mode) {
    case AudioMode::kCodec2_3200: return CODEC2_MODE_3200;
    case AudioMode::kCodec2_1600: return CODEC2_MODE_1600;
    case AudioMode::kCodec2_1300: return CODEC2_MODE_1300;
    case AudioMode::kCodec2_700C: return CODEC2_MODE_700C;
    default: return -1;
  }
}

struct Codec2Deleter {
  void operator()(CODEC2* c) const { codec2_destroy(c); }
};
using Codec2Ptr = std::unique_ptr<CODEC2, Codec2Deleter>;

class Codec2Encoder final : public SpeechEncoder {
 public:
  Codec2Encoder(AudioMode mode, Codec2Ptr c2) : mode_(mode), c2_(std::move(c2)) {}
  std::string Encode(const int16_t* pcm) override {
    const AudioModeInfo& info = GetAudioModeInfo(mode_);
    // codec2_encode takes non-const pointers; it does not write the input.
    in_.assign(pcm, pcm + info.frame_samples);
    std::string out(info.frame_bytes, '\0');
    codec2_encode(c2_.get(), reinterpret_cast<unsigned char*>(out.data()), in_.data());
    return out;
  }
  AudioMode mode() const override { return mode_; }

 private:
  AudioMode mode_;
  Codec2Ptr c2_;
  std::vector<short> in_;
};

class Codec2Decoder final : public SpeechDecoder {
 public:
  Codec2Decoder(AudioMode mode, Codec2Ptr c2)
      : mode_(mode), c2_(std::move(c2)), last_(GetAudioModeInfo(mode).frame_samples, 0) {}

  StatusOr<std::vector<int16_t>> Decode(std::string_view frame) override {
    const AudioModeInfo& info = GetAudioModeInfo(mode_);
    if (static_cast<int>(frame.size()) != info.frame_bytes)
      return Corrupt("codec2 frame of " + std::to_string(frame.size()) + " bytes, want " +
                     std::to_string(info.frame_bytes));
    std::vector<int16_t> out(info.frame_samples);
    codec2_decode(c2_.get(), out.data(), reinterpret_cast<const unsigned char*>(frame.data()));
    last_ = out;
    lost_run_ = 0;
    return out;
  }

  std::vector<int16_t> Conceal(std::string_view) override {
    ++lost_run_;
    std::vector<int16_t> out(last_.size(), 0);
    if (lost_run_ > kCodec2FadeFrames) return out;
    const int shift = lost_run_;  // half the level per lost frame
    for (size_t i = 0; i < out.size(); ++i) out[i] = static_cast<int16_t>(last_[i] >> shift);
    return out;
  }
  AudioMode mode() const override { return mode_; }

 private:
  AudioMode mode_;
  Codec2Ptr c2_;
  std::vector<int16_t> last_;
  int lost_run_ = 0;
};

StatusOr<Codec2Ptr> Open(AudioMode mode) {
  const int m = Codec2Mode(mode);
  if (m < 0) return InvalidArgument(std::string("not a codec2 mode: ") + AudioModeName(mode));
  Codec2Ptr c2(codec2_create(m));
  if (!c2) return Internal(std::string("codec2_create failed for mode ") + AudioModeName(mode));
  const AudioModeInfo& info = GetAudioModeInfo(mode);
  // The table must be the library's, or frames would be cut wrongly.
  if (codec2_samples_per_frame(c2.get()) != info.frame_samples ||
      codec2_bytes_per_frame(c2.get()) != info.frame_bytes)
    return Internal(std::string("libcodec2 frame size differs from Mimic's table for ") +
                    AudioModeName(mode));
  return c2;
}

}  // namespace

StatusOr<std::unique_ptr<SpeechEncoder>> CreateCodec2Encoder(AudioMode mode) {
  MIMIC_ASSIGN_OR_RETURN(Codec2Ptr c2, Open(mode));
  return std::unique_ptr<SpeechEncoder>(new Codec2Encoder(mode, std::move(c2)));
}

StatusOr<std::unique_ptr<SpeechDecoder>> CreateCodec2Decoder(AudioMode mode) {
  MIMIC_ASSIGN_OR_RETURN(Codec2Ptr c2, Open(mode));
  return std::unique_ptr<SpeechDecoder>(new Codec2Decoder(mode, std::move(c2)));
}

}  // namespace mimic
