#include "common/audio/speech_codec.h"

#include "common/audio/speech_codec_impl.h"

namespace mimic {

StatusOr<std::unique_ptr<SpeechEncoder>> CreateSpeechEncoder(AudioMode mode, int opus_bps,
                                                             int expected_loss_percent) {
  if (mode == AudioMode::kNone) return InvalidArgument("no audio mode to encode in");
  if (mode == AudioMode::kOpus) return CreateOpusEncoder(opus_bps, expected_loss_percent);
  return CreateCodec2Encoder(mode);
}

StatusOr<std::unique_ptr<SpeechDecoder>> CreateSpeechDecoder(AudioMode mode) {
  if (mode == AudioMode::kNone) return InvalidArgument("no audio mode to decode");
  if (mode == AudioMode::kOpus) return CreateOpusDecoder();
  return CreateCodec2Decoder(mode);
}

std::string PackAudioFrames(AudioMode mode, const std::vector<std::string>& frames) {
  const AudioModeInfo& info = GetAudioModeInfo(mode);
  std::string out;
  for (const std::string& f : frames) {
    if (!info.fixed_size) out.push_back(static_cast<char>(f.size()));
    out += f;
  }
  return out;
}

StatusOr<uint32_t> CountAudioFrames(AudioMode mode, std::string_view payload) {
  const AudioModeInfo& info = GetAudioModeInfo(mode);
  if (mode == AudioMode::kNone) return Corrupt("audio frames without an audio mode");
  if (payload.empty()) return Corrupt("empty audio block");
  uint32_t n = 0;
  if (info.fixed_size) {
    if (payload.size() % info.frame_bytes != 0) return Corrupt("audio block of partial frames");
    n = static_cast<uint32_t>(payload.size() / info.frame_bytes);
  } else {
    for (size_t at = 0; at < payload.size(); ++n) {
      const size_t len = static_cast<unsigned char>(payload[at++]);
      if (len == 0 || static_cast<int>(len) > info.frame_bytes || payload.size() - at < len)
        return Corrupt("opus frame length " + std::to_string(len));
      at += len;
    }
  }
  if (n > kMaxAudioFramesPerBlock) return Corrupt("audio block of " + std::to_string(n) + " frames");
  return n;
}

StatusOr<std::vector<std::string>> UnpackAudioFrames(AudioMode mode, std::string_view payload,
                                                     uint32_t frame_count) {
  const AudioModeInfo& info = GetAudioModeInfo(mode);
  if (mode == AudioMode::kNone) return Corrupt("audio frames without an audio mode");
  if (frame_count == 0 || frame_count > kMaxAudioFramesPerBlock)
    return Corrupt("audio block of " + std::to_string(frame_count) + " frames");
  std::vector<std::string> frames;
  frames.reserve(frame_count);
  size_t at = 0;
  for (uint32_t i = 0; i < frame_count; ++i) {
    size_t len = info.frame_bytes;
    if (!info.fixed_size) {
      if (at >= payload.size()) return Corrupt("audio block truncated");
      len = static_cast<unsigned char>(payload[at++]);
      if (len == 0 || static_cast<int>(len) > info.frame_bytes)
        return Corrupt("opus frame length " + std::to_string(len));
    }
    if (payload.size() - at < len) return Corrupt("audio block truncated");
    frames.emplace_back(payload.substr(at, len));
    at += len;
  }
  if (at != payload.size()) return Corrupt("audio block has trailing bytes");
  return frames;
}

}  // namespace mimic
