// BundleDecoder: what the playout needs from a codec decoder. The motor
// codec's MotorDecoder is adapted to it (motor_bundle_decoder.h once the
// codec lands); tests use their own.
//
// Decode() turns one bundle into its frames, each with frame_number and
// capture_time_us filled (first + i, capture + i × interval). It may fail
// (corrupt payload, or a predicted frame with no reference): the pipeline
// then skips bundles until one that starts with an intra frame. Reset()
// forgets all history (new session, or after a gap). DecodesAlone() tells
// whether a bundle would decode with no history at all (an intra bundle a
// fresh decoder accepts) without touching the decoder's state: the jitter
// buffer believes a far-off frame number only from such a bundle.
//
// Thread-safety: implementations need none; the pipeline serialises calls.
#pragma once

#include <vector>

#include "common/base/status.h"
#include "common/codec/codec_types.h"

namespace mimic {

class BundleDecoder {
 public:
  virtual ~BundleDecoder() = default;
  virtual Status Decode(const EncodedBundle& bundle, std::vector<MotorFrame>* frames) = 0;
  virtual void Reset() = 0;
  virtual bool DecodesAlone(const EncodedBundle& bundle) const = 0;
};

}  // namespace mimic
