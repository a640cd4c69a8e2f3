// WAV files in and out: 16-bit PCM RIFF/WAVE, what `--audio-in` reads and
// `--audio-out` writes. Reading accepts mono or stereo (stereo is averaged
// to mono: a call is mono) at any rate; the caller checks the rate against
// its mode. Anything else (other sample formats, truncated chunks, sizes
// beyond the file) is one clear kCorrupt/kUnsupported message.
//
// Thread-safety: free functions on values.
#pragma once

#include <string>
#include <string_view>

#include "common/audio/audio_types.h"
#include "common/base/status.h"

namespace mimic {

// At most this long (at 48 kHz) is read, so a hostile header cannot make
// us allocate without bound.
inline constexpr size_t kMaxWavBytes = 256u << 20;

StatusOr<PcmAudio> ParseWav(std::string_view bytes);
StatusOr<PcmAudio> ReadWav(const std::string& path);
std::string EncodeWav(const PcmAudio& audio);
// Written atomically (WriteFileAtomic).
Status WriteWav(const std::string& path, const PcmAudio& audio);

}  // namespace mimic
