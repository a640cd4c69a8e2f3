// RawFrameEncoder: the test payload (tests/receiver/playout/raw_test_codec.h:
// raw float32 frames) behind the sender's FrameEncoder seam, so the
// loopback tests drive the real MotorStream and still check playout
// exactly. Bundles hold `frames_per_bundle` consecutive frames aligned to
// frame numbers (a bundle starts at a multiple of it); the first bundle of
// each intra period, and the first after ForceIntra, is intra. A gap in
// frame numbers drops the unfinished bundle.
#pragma once

#include <optional>
#include <vector>

#include "sender/pipeline/frame_encoder.h"
#include "tests/receiver/playout/raw_test_codec.h"

namespace mimic::testing {

class RawFrameEncoder final : public FrameEncoder {
 public:
  RawFrameEncoder(uint32_t frames_per_bundle, uint32_t intra_period, uint32_t interval_us)
      : frames_per_bundle_(frames_per_bundle),
        intra_period_(intra_period),
        interval_us_(interval_us) {}

  std::vector<EncodedBundle> Push(const MotorFrame& f) override {
    std::vector<EncodedBundle> out;
    if (!pending_.empty() && f.frame_number != pending_.back().frame_number + 1) pending_.clear();
    if (pending_.empty() && f.frame_number % frames_per_bundle_ != 0) return out;
    pending_.push_back(f);
    if (pending_.size() == frames_per_bundle_) out.push_back(Encode());
    return out;
  }
  std::optional<EncodedBundle> Flush() override {
    if (pending_.empty()) return std::nullopt;
    return Encode();
  }
  void ForceIntra() override { force_intra_ = true; }
  int64_t payload_bytes() const override { return payload_bytes_; }
  int64_t bundles() const override { return bundles_; }

 private:
  EncodedBundle Encode() {
    const bool intra = force_intra_ || pending_.front().frame_number % intra_period_ == 0;
    force_intra_ = false;
    // The nominal interval: captured times carry the real jitter.
    EncodedBundle b = RawEncode(pending_, interval_us_, intra);
    pending_.clear();
    payload_bytes_ += static_cast<int64_t>(b.payload.size());
    ++bundles_;
    return b;
  }

  uint32_t frames_per_bundle_, intra_period_, interval_us_;
  std::vector<MotorFrame> pending_;
  bool force_intra_ = true;
  int64_t payload_bytes_ = 0, bundles_ = 0;
};

}  // namespace mimic::testing
