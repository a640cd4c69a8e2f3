// MotorBundleDecoder: the motor codec's MotorDecoder (common/codec/
// motor_codec.h) behind the playout's BundleDecoder interface. A P-frame
// bundle after a gap fails with kUnavailable inside MotorDecoder; the
// pipeline then waits for the next intra bundle.
//
// Thread-safety: none needed (the pipeline serialises calls).
#pragma once

#include "common/codec/motor_codec.h"
#include "receiver/playout/bundle_decoder.h"

namespace mimic {

class MotorBundleDecoder final : public BundleDecoder {
 public:
  Status Decode(const EncodedBundle& bundle, std::vector<MotorFrame>* frames) override {
    auto decoded = decoder_.Decode(bundle);
    if (!decoded.ok()) return decoded.status();
    for (MotorFrame& f : decoded->frames) frames->push_back(std::move(f));
    return Status::Ok();
  }
  void Reset() override { decoder_.Reset(); }
  bool DecodesAlone(const EncodedBundle& bundle) const override {
    if (!bundle.starts_with_intra) return false;
    MotorDecoder fresh;
    return fresh.Decode(bundle).ok();
  }

 private:
  MotorDecoder decoder_;
};

}  // namespace mimic
