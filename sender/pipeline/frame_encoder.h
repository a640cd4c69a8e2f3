// FrameEncoder: what turns the sender's motor frames into bundles — the
// motor codec in mimic-send (MotorFrameEncoder), a raw float payload in the
// loopback tests that check playout exactly. The seam lets the tests drive
// the real MotorStream, new-session rule and all, with either payload.
//
// Contract (the motor codec's): Push returns the bundles a frame completes;
// ForceIntra makes the next bundle start with an intra frame; Flush emits a
// short last bundle.
//
// Thread-safety: not thread-safe; one owner.
#pragma once

#include <optional>
#include <vector>

#include "common/codec/codec_types.h"
#include "common/codec/motor_codec.h"

namespace mimic {

class FrameEncoder {
 public:
  virtual ~FrameEncoder() = default;
  virtual std::vector<EncodedBundle> Push(const MotorFrame& frame) = 0;
  virtual std::optional<EncodedBundle> Flush() = 0;
  virtual void ForceIntra() = 0;
  // Payload bytes and bundles so far.
  virtual int64_t payload_bytes() const = 0;
  virtual int64_t bundles() const = 0;
};

// The motor codec (common/codec/motor_codec.h). Its reconstruction is
// dropped after every frame: the sender never reads it, and a long stream
// would otherwise keep every frame it sent.
class MotorFrameEncoder final : public FrameEncoder {
 public:
  // MIMIC_CHECKs ValidateConfig(config): validate user input first.
  explicit MotorFrameEncoder(const MotorCodecConfig& config) : encoder_(config) {}
  std::vector<EncodedBundle> Push(const MotorFrame& frame) override {
    std::vector<EncodedBundle> out = encoder_.Push(frame);
    encoder_.reconstruction().clear();
    return out;
  }
  std::optional<EncodedBundle> Flush() override { return encoder_.Flush(); }
  void ForceIntra() override { encoder_.ForceIntra(); }
  int64_t payload_bytes() const override { return encoder_.stats().payload_bytes; }
  int64_t bundles() const override { return encoder_.stats().bundles; }

 private:
  MotorEncoder encoder_;
};

}  // namespace mimic
