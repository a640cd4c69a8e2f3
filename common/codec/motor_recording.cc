#include "common/codec/motor_recording.h"

#include <array>
#include <cmath>
#include <cstring>

#include "common/base/file.h"

namespace mimic {
namespace {

constexpr char kMagic[8] = {'M', 'I', 'M', 'I', 'C', 'R', 'E', 'C'};
constexpr size_t kHeaderBytes = 28;
constexpr size_t kRecordBytes = 12 + 4 * kNumControls;

void PutU32(std::string& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
void PutU64(std::string& out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
uint32_t GetU32(const unsigned char* p) {
  return uint32_t{p[0]} | uint32_t{p[1]} << 8 | uint32_t{p[2]} << 16 | uint32_t{p[3]} << 24;
}
uint64_t GetU64(const unsigned char* p) {
  return uint64_t{GetU32(p)} | uint64_t{GetU32(p + 4)} << 32;
}

}  // namespace

std::string SerializeMotorRecording(const MotorRecording& recording) {
  MIMIC_CHECK(recording.frame_rate_millihz > 0);
  MIMIC_CHECK(recording.frames.size() <= kMaxRecordingFrames);
  std::string out;
  out.reserve(kHeaderBytes + recording.frames.size() * kRecordBytes + 4);
  out.append(kMagic, sizeof(kMagic));
  PutU32(out, kRecordingVersion);
  PutU32(out, MotorSetId());
  PutU32(out, kNumControls);
  PutU32(out, recording.frame_rate_millihz);
  PutU32(out, static_cast<uint32_t>(recording.frames.size()));
  for (const MotorFrame& f : recording.frames) {
    PutU32(out, f.frame_number);
    PutU64(out, static_cast<uint64_t>(f.capture_time_us));
    for (int c = 0; c < kNumControls; ++c) {
      uint32_t bits;
      const float v = f.motor[c];
      std::memcpy(&bits, &v, 4);
      PutU32(out, bits);
    }
  }
  PutU32(out, Crc32(out));
  return out;
}

StatusOr<MotorRecording> ParseMotorRecording(std::string_view bytes) {
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  if (bytes.size() < sizeof(kMagic) || std::memcmp(p, kMagic, sizeof(kMagic)) != 0) {
    return Corrupt("not a motor recording (bad magic)");
  }
  if (bytes.size() < kHeaderBytes + 4) return Corrupt("truncated header");
  const uint32_t version = GetU32(p + 8);
  if (version != kRecordingVersion) {
    return Unsupported("recording format version " + std::to_string(version) + ", expected " +
                       std::to_string(kRecordingVersion));
  }
  const uint32_t set_id = GetU32(p + 12);
  const uint32_t count = GetU32(p + 16);
  if (set_id != MotorSetId() || count != kNumControls) {
    char msg[160];
    std::snprintf(msg, sizeof(msg),
                  "recording is for muscle set 0x%08x with %u controls; this build has 0x%08x "
                  "with %d",
                  set_id, count, MotorSetId(), kNumControls);
    return Unsupported(msg);
  }
  MotorRecording rec;
  rec.frame_rate_millihz = GetU32(p + 20);
  if (rec.frame_rate_millihz < 100 || rec.frame_rate_millihz > 1000000) {
    return Corrupt("frame rate " + std::to_string(rec.frame_rate_millihz) +
                   " mHz outside [100, 1000000]");
  }
  const uint32_t frames = GetU32(p + 24);
  if (frames > kMaxRecordingFrames) {
    return Corrupt("frame count " + std::to_string(frames) + " exceeds the maximum");
  }
  const size_t expected = kHeaderBytes + size_t{frames} * kRecordBytes + 4;
  if (bytes.size() != expected) {
    return Corrupt((bytes.size() < expected ? "truncated: " : "trailing bytes: ") +
                   std::to_string(bytes.size()) + " bytes for " + std::to_string(frames) +
                   " frames, expected " + std::to_string(expected));
  }
  if (Crc32(bytes.substr(0, expected - 4)) != GetU32(p + expected - 4)) {
    return Corrupt("checksum mismatch");
  }
  rec.frames.resize(frames);
  for (uint32_t i = 0; i < frames; ++i) {
    const unsigned char* r = p + kHeaderBytes + size_t{i} * kRecordBytes;
    MotorFrame& f = rec.frames[i];
    f.frame_number = GetU32(r);
    f.capture_time_us = static_cast<Micros>(GetU64(r + 4));
    for (int c = 0; c < kNumControls; ++c) {
      const uint32_t bits = GetU32(r + 12 + 4 * c);
      float v;
      std::memcpy(&v, &bits, 4);
      f.motor[c] = v;
    }
    if (!IsInRange(f.motor)) {
      return Corrupt("frame " + std::to_string(i) + ": a control is non-finite or out of range");
    }
    if (f.capture_time_us < 0) return Corrupt("frame " + std::to_string(i) + ": negative time");
    if (i > 0) {
      const MotorFrame& prev = rec.frames[i - 1];
      const uint32_t step = f.frame_number - prev.frame_number;
      if (step == 0 || step >= (1u << 31)) {
        return Corrupt("frame " + std::to_string(i) + ": frame number does not increase");
      }
      if (f.capture_time_us < prev.capture_time_us) {
        return Corrupt("frame " + std::to_string(i) + ": capture time goes backwards");
      }
    }
  }
  return rec;
}

Status WriteMotorRecording(const std::string& path, const MotorRecording& recording) {
  return WriteFileAtomic(path, SerializeMotorRecording(recording));
}

StatusOr<MotorRecording> ReadMotorRecording(const std::string& path) {
  auto bytes = ReadFile(path, kHeaderBytes + size_t{kMaxRecordingFrames} * kRecordBytes + 4);
  if (!bytes.ok()) return bytes.status();
  auto rec = ParseMotorRecording(*bytes);
  if (!rec.ok()) return rec.status().WithContext(path);
  return rec;
}

}  // namespace mimic
