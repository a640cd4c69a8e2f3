// SpeechEncoder / SpeechDecoder: one speech codec frame at a time, over
// Codec2 (libcodec2) or Opus (libopus). Nothing here is signal processing
// of our own: the libraries code, decode and (Opus) conceal; for Codec2,
// whose decoder has no loss input, a lost frame repeats the last decoded
// one at half the level each time, then silence (kCodec2FadeFrames).
//
// Frames are GetAudioModeInfo(mode).frame_samples long at its sample_rate.
// A block on the wire packs several frames (PackAudioFrames): Codec2 frames
// are fixed-size and simply concatenated; each Opus frame is preceded by
// one length byte.
//
// Bad input: a frame of the wrong size, or one Opus refuses, is kCorrupt
// (the caller counts it and conceals); never a crash.
// Thread-safety: one instance per thread; instances are independent.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "common/audio/audio_mode.h"
#include "common/base/status.h"

namespace mimic {

class SpeechEncoder {
 public:
  virtual ~SpeechEncoder() = default;
  // `pcm` is exactly frame_samples long; returns the coded frame.
  virtual std::string Encode(const int16_t* pcm) = 0;
  virtual AudioMode mode() const = 0;
};

class SpeechDecoder {
 public:
  virtual ~SpeechDecoder() = default;
  // One coded frame → frame_samples samples.
  virtual StatusOr<std::vector<int16_t>> Decode(std::string_view frame) = 0;
  // The frame due now was lost. `next` is the frame after it when it has
  // already arrived (Opus decodes its in-band FEC copy), else empty.
  virtual std::vector<int16_t> Conceal(std::string_view next) = 0;
  virtual AudioMode mode() const = 0;
};

// Codec2 frames repeated (fading) before a loss turns to silence.
inline constexpr int kCodec2FadeFrames = 3;

// `opus_bps` is used in kOpus only (kMinOpusBps..kMaxOpusBps); the encoder
// expects `expected_loss_percent` loss for its FEC. kInvalidArgument for
// kNone or a rate out of range; kInternal if the library refuses.
StatusOr<std::unique_ptr<SpeechEncoder>> CreateSpeechEncoder(AudioMode mode, int opus_bps = 12000,
                                                             int expected_loss_percent = 10);
StatusOr<std::unique_ptr<SpeechDecoder>> CreateSpeechDecoder(AudioMode mode);

// Frames of one mode ↔ a block payload. Unpack checks every length against
// the mode (kCorrupt on any mismatch, trailing bytes included).
std::string PackAudioFrames(AudioMode mode, const std::vector<std::string>& frames);
StatusOr<std::vector<std::string>> UnpackAudioFrames(AudioMode mode, std::string_view payload,
                                                     uint32_t frame_count);
// How many frames of `mode` a block payload packs (the compact wire framing
// sends no count): Codec2, its length over the frame size; Opus, by
// walking the length bytes. kCorrupt when the payload is not a whole
// number of valid frames, or holds more than kMaxAudioFramesPerBlock.
StatusOr<uint32_t> CountAudioFrames(AudioMode mode, std::string_view payload);

}  // namespace mimic
