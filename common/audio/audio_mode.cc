#include "common/audio/audio_mode.h"

#include <array>

namespace mimic {
namespace {

// Codec2 frame sizes are its own (codec2_bits_per_frame rounded up to
// bytes); speech_codec_test checks them against the library.
constexpr std::array<AudioModeInfo, 6> kModes{{
    {AudioMode::kNone, "none", 0, 0, 0, true, 0, 0},
    {AudioMode::kCodec2_3200, "3200", 8000, 160, 8, true, 3200, 14'000},
    {AudioMode::kCodec2_1600, "1600", 8000, 320, 8, true, 1600, 28'000},
    {AudioMode::kCodec2_1300, "1300", 8000, 320, 7, true, 1300, 36'000},
    {AudioMode::kCodec2_700C, "700C", 8000, 320, 4, true, 700, 47'000},
    // 20 ms at 16 kHz; 16 kbit/s is 40 bytes a frame, FEC included, so 120
    // bytes is ample and bounds what a peer may claim.
    {AudioMode::kOpus, "opus", 16000, 320, 120, false, 12000, 1'000},
}};

}  // namespace

const AudioModeInfo& GetAudioModeInfo(AudioMode mode) {
  for (const AudioModeInfo& m : kModes)
    if (m.mode == mode) return m;
  return kModes[0];
}

std::optional<AudioMode> ParseAudioMode(std::string_view text) {
  if (text.substr(0, 3) == "c2-") text.remove_prefix(3);
  for (const AudioModeInfo& m : kModes)
    if (text == m.name) return m.mode;
  if (text == "700c") return AudioMode::kCodec2_700C;
  return std::nullopt;
}

std::optional<AudioMode> AudioModeFromWire(uint32_t id) {
  for (const AudioModeInfo& m : kModes)
    if (static_cast<uint32_t>(m.mode) == id) return m.mode;
  return std::nullopt;
}

const char* AudioModeName(AudioMode mode) { return GetAudioModeInfo(mode).name; }

std::string AudioModeList() {
  std::string out;
  for (size_t i = 1; i < kModes.size(); ++i) {
    if (!out.empty()) out += ", ";
    out += kModes[i].name;
  }
  return out;
}

}  // namespace mimic
