// A test-only stand-in for the motor codec: frames travel as raw float32
// (little-endian, kNumControls per frame), so tests can check the playout
// exactly. It keeps the real codec's contract: a bundle that does not start
// with an intra frame decodes only right after the previous bundle
// (P-frames need their reference), so the pipeline's resynchronisation is
// exercised.
#pragma once

#include <cmath>
#include <cstring>
#include <vector>

#include "common/codec/codec_types.h"
#include "receiver/playout/bundle_decoder.h"

namespace mimic::testing {

inline EncodedBundle RawEncode(const std::vector<MotorFrame>& frames, uint32_t interval_us,
                               bool intra) {
  EncodedBundle b;
  b.first_frame = frames.front().frame_number;
  b.frame_count = static_cast<uint32_t>(frames.size());
  b.capture_time_us = frames.front().capture_time_us;
  b.frame_interval_us = interval_us;
  b.starts_with_intra = intra;
  for (const MotorFrame& f : frames) {
    for (int i = 0; i < kNumControls; ++i) {
      const float v = f.motor[i];
      char bytes[4];
      std::memcpy(bytes, &v, 4);
      b.payload.append(bytes, 4);
    }
  }
  return b;
}

class RawDecoder final : public BundleDecoder {
 public:
  Status Decode(const EncodedBundle& b, std::vector<MotorFrame>* frames) override {
    if (b.payload.size() != static_cast<size_t>(b.frame_count) * kNumControls * 4) {
      return Corrupt("raw payload size");
    }
    if (!b.starts_with_intra && (!have_ref_ || b.first_frame != next_)) {
      return Corrupt("P-frame without its reference");
    }
    for (uint32_t k = 0; k < b.frame_count; ++k) {
      MotorFrame f;
      f.frame_number = b.first_frame + k;
      f.capture_time_us = b.capture_time_us + static_cast<Micros>(k) * b.frame_interval_us;
      for (int i = 0; i < kNumControls; ++i) {
        float v;
        std::memcpy(&v, b.payload.data() + (k * kNumControls + i) * 4, 4);
        if (!std::isfinite(v)) return Corrupt("non-finite value");
        f.motor[i] = v;
      }
      frames->push_back(f);
    }
    have_ref_ = true;
    next_ = b.first_frame + b.frame_count;
    return Status::Ok();
  }
  void Reset() override { have_ref_ = false; }
  bool DecodesAlone(const EncodedBundle& b) const override {
    RawDecoder fresh;
    std::vector<MotorFrame> frames;
    return b.starts_with_intra && fresh.Decode(b, &frames).ok();
  }

 private:
  bool have_ref_ = false;
  uint32_t next_ = 0;
};

}  // namespace mimic::testing
