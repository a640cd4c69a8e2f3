// MouthAperture: a person's jaw opening from the observer's mouth opening
// (observation.h: the inner lips' gap over their width), so the far face
// opens its mouth as far as the person does:
//
//   jaw_open = clamp((mouth_open − closed) · kJawPerOpening, 0, 1)
//
// with `closed` the person's reading with the lips together: the 10th
// percentile over the calibration's frames (dlib reads closed lips at
// 0.01–0.03 on the real clips, not 0), held in [0, kMaxClosed] so a
// calibration spent talking cannot make an open mouth the rest. The far
// face's own mouth reads 0.045 closed and opens about one unit of mouth
// opening per unit of jaw_open (mimic-face at jaw_open 0, 0.2, 0.4, 0.6,
// 0.8 read 0.045, 0.22, 0.44, 0.64, 0.85 by mimic-observe --no-track), so
// kJawPerOpening is 1.
//
// The views' read-out of the mouth window followed the jaw at r 0.80–0.95
// against the observer on the real clips and fell to 0.71 on a darkened
// one; this reading follows it as well as the landmarks do (docs/
// perception.md, "The observed face").
//
// Units: mouth openings are unitless ratios; jaw_open an activation in
// [0, 1]. Thread-safety: a value.
#pragma once

#include <vector>

namespace mimic {

class MouthAperture {
 public:
  static constexpr float kJawPerOpening = 1.0f;
  static constexpr float kMaxClosed = 0.1f;
  static constexpr float kClosedQuantile = 0.1f;
  static constexpr int kMinFrames = 20;

  MouthAperture() = default;
  explicit MouthAperture(float closed);

  // From the mouth openings of the calibration's frames (NaNs skipped);
  // not valid() with fewer than kMinFrames readings.
  static MouthAperture FromCalibration(const std::vector<float>& mouth_open);

  bool valid() const { return valid_; }
  float closed() const { return closed_; }
  // 0 for a non-finite reading.
  float Jaw(float mouth_open) const;

 private:
  float closed_ = 0;
  bool valid_ = false;
};

}  // namespace mimic
