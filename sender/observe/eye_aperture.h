// EyeAperture: a person's upper-lid closure from the observer's eye aspect
// ratio (observation.h), per eye:
//
//   lid = 0 at `open`, 0.5 at `half`, 1 at `shut`, linear between (and
//         clamped beyond)
//
// with `open` the eye's wide-open aspect (the 90th percentile over the
// calibration's frames), `half` 0.7 × its median — a blink by the common
// rule (the aspect under 70 % of the person's usual; the fidelity
// measure's too) shows lids at least half shut — and `shut` 0.3 × the
// median, where the lids meet. People's open eyes differ (0.25–0.35 in
// the real clips); a fixed scale would not.
//
// A calibration spent with the eyes mostly shut (someone crying) must not
// make shut the norm: `open` is held in [kMinOpen, kMaxOpen], the median
// used for `half` and `shut` in [0.8 × open, open].
//
// Units: aspect ratios are unitless; lids are activations in [0, 1].
// Thread-safety: a value.
#pragma once

#include <vector>

namespace mimic {

struct EyeRange {
  float open = 0.3f;
  float half = 0.2f;
  float shut = 0.09f;
};

class EyeAperture {
 public:
  static constexpr float kMinOpen = 0.22f;
  static constexpr float kMaxOpen = 0.45f;
  static constexpr float kHalfFraction = 0.7f;
  static constexpr float kShutFraction = 0.3f;
  static constexpr int kMinFrames = 20;

  EyeAperture() = default;
  EyeAperture(EyeRange left, EyeRange right) : left_(left), right_(right), valid_(true) {}

  // From the aspect ratios of the calibration's frames (subject's left and
  // right eye; NaNs skipped); not valid() when either eye has fewer than
  // kMinFrames readings.
  static EyeAperture FromCalibration(const std::vector<float>& ear_left,
                                     const std::vector<float>& ear_right);

  // The same `open`, with `half` and `shut` from these medians (held in
  // [0.8 × open, open] as at calibration); invalid stays invalid.
  EyeAperture WithMedians(float median_left, float median_right) const;

  bool valid() const { return valid_; }
  float LidLeft(float ear) const { return Lid(left_, ear); }
  float LidRight(float ear) const { return Lid(right_, ear); }
  const EyeRange& left() const { return left_; }
  const EyeRange& right() const { return right_; }

 private:
  static float Lid(const EyeRange& range, float ear);
  EyeRange left_, right_;
  bool valid_ = false;
};

// The far face's own narrowing with a pitched head: the eye aspect ratio
// the observer reads on Mimic's rendered face pitched by `pitch` radians
// (head_pitch, + chin down), over the same face's at pitch 0 (1 at 0, under
// 1 either way; linear between the measured pitches, the ends held
// beyond). A pitched head foreshortens the eye, so the far face draws a
// narrower eye for the same lids; a person's aspect ratio already carries
// their own foreshortening, and the lids read from it unchanged would
// narrow the far eye twice (docs/perception.md, "The far face's pitch").
float FarEyeAspectAtPitch(float pitch);

}  // namespace mimic
