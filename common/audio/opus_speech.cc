// Opus behind SpeechEncoder/SpeechDecoder (speech_codec.h): VOIP
// application, in-band FEC on, so a lost frame is rebuilt from the copy
// the next one carries when that has arrived, else by Opus's own PLC.
#include <opus/opus.h>

#include <algorithm>

#include "common/audio/speech_codec_impl.h"

namespace mimic {
namespace {

const AudioModeInfo& Info() { return GetAudioModeInfo(AudioMode::kOpus); }

class OpusSpeechEncoder final : public SpeechEncoder {
 public:
  explicit OpusSpeechEncoder(OpusEncoder* enc) : enc_(enc) {}
  ~OpusSpeechEncoder() override { opus_encoder_destroy(enc_); }
  std::string Encode(const int16_t* pcm) override {
    unsigned char buf[256];
    const int n = opus_encode(enc_, pcm, Info().frame_samples, buf,
                              std::min<int>(sizeof buf, Info().frame_bytes));
    // Only a programming error (bad size) makes opus_encode fail; send an
    // empty frame, which the receiver conceals.
    return n > 0 ? std::string(reinterpret_cast<char*>(buf), n) : std::string();
  }
  AudioMode mode() const override { return AudioMode::kOpus; }

 private:
  OpusEncoder* enc_;
};

class OpusSpeechDecoder final : public SpeechDecoder {
 public:
  explicit OpusSpeechDecoder(OpusDecoder* dec) : dec_(dec) {}
  ~OpusSpeechDecoder() override { opus_decoder_destroy(dec_); }

  StatusOr<std::vector<int16_t>> Decode(std::string_view frame) override {
    if (frame.empty() || static_cast<int>(frame.size()) > Info().frame_bytes)
      return Corrupt("opus frame of " + std::to_string(frame.size()) + " bytes");
    // A frame must decode to exactly one frame's samples: a longer one
    // (another frame size) would desynchronise the playout clock.
    if (opus_packet_get_nb_samples(reinterpret_cast<const unsigned char*>(frame.data()),
                                   static_cast<opus_int32>(frame.size()),
                                   Info().sample_rate) != Info().frame_samples)
      return Corrupt("opus frame not of " + std::to_string(Info().frame_samples) + " samples");
    std::vector<int16_t> out(Info().frame_samples);
    const int n = opus_decode(dec_, reinterpret_cast<const unsigned char*>(frame.data()),
                              static_cast<opus_int32>(frame.size()), out.data(),
                              Info().frame_samples, 0);
    if (n != Info().frame_samples) return Corrupt(std::string("opus: ") + opus_strerror(n));
    return out;
  }

  std::vector<int16_t> Conceal(std::string_view next) override {
    std::vector<int16_t> out(Info().frame_samples, 0);
    int n = -1;
    if (!next.empty() && static_cast<int>(next.size()) <= Info().frame_bytes)
      n = opus_decode(dec_, reinterpret_cast<const unsigned char*>(next.data()),
                      static_cast<opus_int32>(next.size()), out.data(), Info().frame_samples, 1);
    if (n != Info().frame_samples)
      n = opus_decode(dec_, nullptr, 0, out.data(), Info().frame_samples, 0);
    if (n != Info().frame_samples) std::fill(out.begin(), out.end(), 0);
    return out;
  }
  AudioMode mode() const override { return AudioMode::kOpus; }

 private:
  OpusDecoder* dec_;
};

}  // namespace

StatusOr<std::unique_ptr<SpeechEncoder>> CreateOpusEncoder(int bps, int expected_loss_percent) {
  if (bps < kMinOpusBps || bps > kMaxOpusBps)
    return InvalidArgument("opus bitrate " + std::to_string(bps) + " outside " +
                           std::to_string(kMinOpusBps) + ".." + std::to_string(kMaxOpusBps) +
                           " bit/s");
  int err = 0;
  OpusEncoder* enc = opus_encoder_create(Info().sample_rate, 1, OPUS_APPLICATION_VOIP, &err);
  if (err != OPUS_OK || !enc) return Internal(std::string("opus encoder: ") + opus_strerror(err));
  opus_encoder_ctl(enc, OPUS_SET_BITRATE(bps));
  opus_encoder_ctl(enc, OPUS_SET_INBAND_FEC(1));
  opus_encoder_ctl(enc, OPUS_SET_PACKET_LOSS_PERC(expected_loss_percent));
  opus_encoder_ctl(enc, OPUS_SET_SIGNAL(OPUS_SIGNAL_VOICE));
  return std::unique_ptr<SpeechEncoder>(new OpusSpeechEncoder(enc));
}

StatusOr<std::unique_ptr<SpeechDecoder>> CreateOpusDecoder() {
  int err = 0;
  OpusDecoder* dec = opus_decoder_create(Info().sample_rate, 1, &err);
  if (err != OPUS_OK || !dec) return Internal(std::string("opus decoder: ") + opus_strerror(err));
  return std::unique_ptr<SpeechDecoder>(new OpusSpeechDecoder(dec));
}

}  // namespace mimic
