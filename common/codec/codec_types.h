// Plain values passed between the motor codec, the transport and the
// receiver's playout. No behaviour here; see motor_codec.h for the codec.
//
// Times are microseconds on the sender's monotonic clock (Micros).
// Thread-safety: values.
#pragma once

#include <cstdint>
#include <string>

#include "common/base/clock.h"
#include "common/motor/motor_set.h"

namespace mimic {

// Limits every bundle obeys; the decoder rejects anything beyond them before
// reading further. kMaxBundlePayloadBytes keeps a FramePacket (plus AEAD and
// IPv6 headers) inside a 1500-byte MTU.
inline constexpr uint32_t kMaxFramesPerBundle = 30;
inline constexpr uint32_t kMaxBundlePayloadBytes = 1200;

// One captured frame's motor state, as the sender's mapper produces it.
struct MotorFrame {
  uint32_t frame_number = 0;  // +1 per captured frame, wraps at 2^32
  Micros capture_time_us = 0;
  MotorVector motor = NeutralMotorVector();
};

// A bundle of consecutive encoded frames: what one FramePacket carries.
// `payload` is the codec bitstream (docs/bitstream.md).
struct EncodedBundle {
  uint32_t first_frame = 0;
  uint32_t frame_count = 0;
  Micros capture_time_us = 0;     // of the first frame
  uint32_t frame_interval_us = 0; // nominal spacing of the frames
  bool starts_with_intra = false; // first frame decodable without history
  std::string payload;
};

}  // namespace mimic
