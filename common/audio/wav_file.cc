#include "common/audio/wav_file.h"

#include <cstring>

#include "common/base/file.h"

namespace mimic {
namespace {

uint32_t U32(std::string_view b, size_t at) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b[at + i]);
  return v;
}
uint16_t U16(std::string_view b, size_t at) {
  return static_cast<uint16_t>(static_cast<unsigned char>(b[at]) |
                               (static_cast<unsigned char>(b[at + 1]) << 8));
}
void Put32(std::string* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void Put16(std::string* out, uint16_t v) {
  out->push_back(static_cast<char>(v & 0xff));
  out->push_back(static_cast<char>(v >> 8));
}

}  // namespace

StatusOr<PcmAudio> ParseWav(std::string_view b) {
  if (b.size() < 12 || b.substr(0, 4) != "RIFF" || b.substr(8, 4) != "WAVE")
    return Corrupt("not a RIFF/WAVE file");
  int channels = 0, rate = 0, bits = 0;
  bool have_fmt = false;
  size_t at = 12;
  while (at + 8 <= b.size()) {
    const std::string_view id = b.substr(at, 4);
    const uint32_t size = U32(b, at + 4);
    at += 8;
    // ffmpeg and espeak-ng write 0 or 0xFFFFFFFF for a streamed data
    // chunk's size: the data runs to the end of the file.
    const size_t avail = b.size() - at;
    const size_t len = (id == "data" && (size == 0 || size == 0xffffffffu || size > avail))
                           ? avail
                           : size;
    if (len > avail) return Corrupt("WAV chunk '" + std::string(id) + "' runs past the end");
    if (id == "fmt ") {
      if (len < 16) return Corrupt("WAV fmt chunk too short");
      const uint16_t format = U16(b, at);
      channels = U16(b, at + 2);
      rate = static_cast<int>(U32(b, at + 4));
      bits = U16(b, at + 14);
      // 0xFFFE (extensible) carries PCM too; its subformat is checked by
      // the bit depth below being the only one we read.
      if (format != 1 && format != 0xfffe)
        return Unsupported("WAV format " + std::to_string(format) + " (want 16-bit PCM)");
      have_fmt = true;
    } else if (id == "data") {
      if (!have_fmt) return Corrupt("WAV data before fmt");
      if (bits != 16) return Unsupported("WAV of " + std::to_string(bits) + "-bit samples (want 16)");
      if (channels < 1 || channels > 2)
        return Unsupported("WAV of " + std::to_string(channels) + " channels (want 1 or 2)");
      if (rate < 4000 || rate > 192000) return Corrupt("WAV rate " + std::to_string(rate) + " Hz");
      PcmAudio out;
      out.sample_rate = rate;
      const size_t n = len / (2 * channels);
      out.samples.resize(n);
      for (size_t i = 0; i < n; ++i) {
        int sum = 0;
        for (int c = 0; c < channels; ++c)
          sum += static_cast<int16_t>(U16(b, at + (i * channels + c) * 2));
        out.samples[i] = static_cast<int16_t>(sum / channels);
      }
      return out;
    }
    at += len + (len & 1);  // chunks are padded to even sizes
  }
  return Corrupt("WAV without a data chunk");
}

StatusOr<PcmAudio> ReadWav(const std::string& path) {
  MIMIC_ASSIGN_OR_RETURN(std::string bytes, ReadFile(path, kMaxWavBytes));
  StatusOr<PcmAudio> pcm = ParseWav(bytes);
  if (!pcm.ok()) return pcm.status().WithContext(path);
  return pcm;
}

std::string EncodeWav(const PcmAudio& audio) {
  const uint32_t data = static_cast<uint32_t>(audio.samples.size() * 2);
  std::string out = "RIFF";
  Put32(&out, 36 + data);
  out += "WAVEfmt ";
  Put32(&out, 16);
  Put16(&out, 1);  // PCM
  Put16(&out, 1);  // mono
  Put32(&out, static_cast<uint32_t>(audio.sample_rate));
  Put32(&out, static_cast<uint32_t>(audio.sample_rate) * 2);
  Put16(&out, 2);
  Put16(&out, 16);
  out += "data";
  Put32(&out, data);
  for (int16_t s : audio.samples) Put16(&out, static_cast<uint16_t>(s));
  return out;
}

Status WriteWav(const std::string& path, const PcmAudio& audio) {
  return WriteFileAtomic(path, EncodeWav(audio));
}

}  // namespace mimic
