// SmileWidth: how far a person's mouth has widened, from the observer's
// mouth width (observation.h: the outer lip corners' distance over the
// inter-ocular distance), as the level of the far face's zygomatic major:
//
//   smile = clamp((width − rest) / kWidthPerZygomatic, 0, 1)
//
// with `rest` the person's mouth width at its narrowest usual: the 10th
// percentile over the calibration's frames (a talking mouth spends most
// of its time wider than at rest, and opening the jaw narrows it).
// kWidthPerZygomatic is how far the far face's own mouth widens per unit
// of both zygomatics, so that it widens as far as the person's did: the
// least-squares slope of mimic-observe --no-track's width on mimic-face
// renders at 10 levels in 0..1, at three framings (640x480 zoom 1.5,
// 400x300 zoom 1.3, 560x420 zoom 1.7), was 0.172 on the generic head and
// 0.165 and 0.176 on cap13's and cap12's personalised heads (one framing
// alone read 0.21: dlib's corners wander by 0.01-0.02 from render to
// render).
//
// The landmark teacher's fit of the zygomatics followed the observer's
// width at r 0.74–0.77 on cap12 and cap13 (its model's corners also move
// with the other lip muscles); the width itself is what the observer, and
// an outside judge, read. The level sets how far both sides smile; the
// fit still says which side smiles more (ObservedFaceStage).
//
// Units: widths in IOD; levels are activations in [0, 1].
// Thread-safety: a value.
#pragma once

#include <vector>

namespace mimic {

class SmileWidth {
 public:
  static constexpr float kWidthPerZygomatic = 0.17f;
  static constexpr float kRestQuantile = 0.1f;
  static constexpr int kMinFrames = 20;

  SmileWidth() = default;
  explicit SmileWidth(float rest);

  // From the mouth widths of the calibration's frames (NaNs skipped); not
  // valid() with fewer than kMinFrames readings.
  static SmileWidth FromCalibration(const std::vector<float>& mouth_width);

  bool valid() const { return valid_; }
  float rest() const { return rest_; }
  // 0 for a non-finite reading.
  float Level(float width) const;

 private:
  float rest_ = 0;
  bool valid_ = false;
};

}  // namespace mimic
