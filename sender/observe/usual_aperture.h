// UsualAperture: follows a person's usual eye aspect ratio through the
// call, so that EyeAperture's blink point (0.7 × the usual, eye_aperture.h)
// is the person's over the whole call rather than over the calibration's
// first seconds alone. People blink less or squint more once a call
// settles, the light changes, and twelve seconds hold few frames: on the
// real clips the calibration's median was off the whole clip's by up to
// 9 %, enough to miss the shallow blinks (franck) or to read dips as
// blinks.
//
// Per eye, a histogram of the aspect ratios seen (bins of kBinWidth), seeded
// with the starting range's median at the weight of kSeedFrames frames (the
// calibration's, or a profile's), then one count per observed frame. Every
// kRefreshFrames readings the median of the histogram replaces the range's
// (EyeAperture::WithMedians: `open` stays, the median is held in
// [0.8 × open, open] as at calibration). Cumulative, not windowed: the
// scale settles instead of following every minute of the call.
//
// Units: aspect ratios are unitless. Thread-safety: a value; one owner.
#pragma once

#include <array>
#include <cstdint>

#include "sender/observe/eye_aperture.h"

namespace mimic {

class UsualAperture {
 public:
  static constexpr float kBinWidth = 0.0025f;
  static constexpr int kBins = 240;  // aspect ratios 0 .. 0.6
  static constexpr int64_t kSeedFrames = 300;
  static constexpr int64_t kRefreshFrames = 25;

  explicit UsualAperture(const EyeAperture& start);

  // One observed frame's aspect ratios (subject's left, right); NaNs and
  // non-positive values skipped.
  void Add(float ear_left, float ear_right);

  // The starting aperture with the usual medians so far.
  const EyeAperture& aperture() const { return aperture_; }
  // Median of one eye's histogram (0 = left), at the bin centre.
  float Median(int eye) const;

 private:
  using Histogram = std::array<int64_t, kBins>;
  // Adds `weight` counts of `ear`; false (nothing counted) for no reading.
  bool Count(Histogram* h, int64_t* total, float ear, int64_t weight);

  EyeAperture start_, aperture_;
  Histogram hist_[2]{};
  int64_t total_[2] = {0, 0};
  int64_t since_refresh_ = 0;
};

}  // namespace mimic
