// Motor recordings: a file of MotorFrames, the input of the bitrate tool and
// of the sender's record/replay. Format (little-endian; docs/bitstream.md):
//
//   offset size  field
//   0      8     magic "MIMICREC"
//   8      4     format version (1)
//   12     4     muscle-set id (MotorSetId()) the values are in
//   16     4     control count (kNumControls)
//   20     4     frame rate, millihertz (30000 = 30 fps)
//   24     4     frame count N
//   28     N*R   frames, R = 12 + 4 * control count bytes each:
//                  u32 frame number, i64 capture time (us), f32 controls
//   28+N*R 4     CRC-32 (IEEE 802.3) of every byte before it
//
// Files are written atomically (WriteFileAtomic). Loading validates
// everything: magic, version, muscle set, counts against the file size,
// the checksum, finite in-range values, strictly increasing frame numbers
// and non-decreasing times; any failure is one clear Status.
//
// Thread-safety: functions are reentrant.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "common/base/crc32.h"
#include "common/base/status.h"
#include "common/codec/codec_types.h"

namespace mimic {

inline constexpr uint32_t kRecordingVersion = 1;
inline constexpr uint32_t kMaxRecordingFrames = 10'000'000;  // ~93 h at 30 fps

struct MotorRecording {
  uint32_t frame_rate_millihz = 30000;
  std::vector<MotorFrame> frames;
};

// MIMIC_CHECKs that the frame rate is positive; values are stored as given
// (callers pass clamped vectors; the reader rejects out-of-range ones).
std::string SerializeMotorRecording(const MotorRecording& recording);
StatusOr<MotorRecording> ParseMotorRecording(std::string_view bytes);

Status WriteMotorRecording(const std::string& path, const MotorRecording& recording);
StatusOr<MotorRecording> ReadMotorRecording(const std::string& path);

}  // namespace mimic
