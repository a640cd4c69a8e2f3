// The speech codec modes a call can carry (issue 19): Codec2's low-rate
// modes for the budget call, Opus for quality. One table, read by the
// codecs, the Hello negotiation, the status line and the bitrate tool.
//
// Wire ids are stable (Hello.audio_mode, docs/wire-format.md); 0 = no audio.
// Units: samples per second, microseconds, bits per second.
// Thread-safety: constants and pure functions.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "common/base/clock.h"

namespace mimic {

enum class AudioMode : uint32_t {
  kNone = 0,
  kCodec2_3200 = 1,
  kCodec2_1600 = 2,
  kCodec2_1300 = 3,
  kCodec2_700C = 4,
  kOpus = 5,
};

struct AudioModeInfo {
  AudioMode mode;
  const char* name;        // what --audio-mode takes and the status line shows
  int sample_rate;         // Hz, mono
  int frame_samples;       // one codec frame
  int frame_bytes;         // fixed size (Codec2); the largest allowed (Opus)
  bool fixed_size;         // every frame exactly frame_bytes
  int nominal_bps;         // the codec's rate (Opus: the default target)
  // How much later a sound's onset comes out of the decoder than it went
  // into the encoder (Codec2 interpolates between frames, so about a frame
  // for the 40 ms modes); the face is held back this much more to meet it.
  // From mimic-avsync (the mean offset of the jaw from the audio onsets
  // without this term), rounded to the millisecond.
  Micros onset_delay_us;
  Micros frame_us() const { return int64_t{frame_samples} * 1'000'000 / sample_rate; }
};

// The row for `mode`; kNone has sample_rate 0.
const AudioModeInfo& GetAudioModeInfo(AudioMode mode);
// "1300", "c2-1300", "opus", "none" (case-sensitive); nullopt otherwise.
std::optional<AudioMode> ParseAudioMode(std::string_view text);
// A wire id to a mode; nullopt when unknown (a peer's Hello).
std::optional<AudioMode> AudioModeFromWire(uint32_t id);
const char* AudioModeName(AudioMode mode);
// "3200, 1600, 1300, 700C, opus": for --help and error lines.
std::string AudioModeList();

// Opus target rates the mode accepts (issue 19: 6-16 kbit/s).
inline constexpr int kMinOpusBps = 6000;
inline constexpr int kMaxOpusBps = 16000;
// Frames of one mode in one AudioFrames block (docs/wire-format.md): 1 s
// of the shortest frames, so a block always fits a datagram.
inline constexpr uint32_t kMaxAudioFramesPerBlock = 50;
inline constexpr size_t kMaxAudioBlockBytes = 800;

}  // namespace mimic
