// What the sender's smoothing filter (sender/map/activation_filter.h) does
// to a recording: how much calmer still stretches get, and how much later
// the fast movements come out. The bench rows smoothing.still_jitter_ratio
// and smoothing.added_lag_ms are these, as means over the committed
// recordings (deploy/bench.d/smoothing.sh).
//
//   still frame   for control c at frame t: the raw signal's 0.2 s moving
//                 average stays within kStillBand of its range over the
//                 0.6 s window centred on t (the control is not moving;
//                 what changes frame to frame is tracker jitter)
//   jitter        RMS over still (c, t) of y_c(t) − y_c(t−1), in units of
//                 each control's range; the ratio is smoothed over raw
//   lag           for the jaw and each upper lid: the shift τ (sub-frame,
//                 parabolic peak of the normalised cross-correlation of the
//                 mean-removed signals over |τ| ≤ 4 frames) at which the
//                 smoothed signal best matches the raw one, in ms; the
//                 reported added lag is the largest of the three; the
//                 smile's lag (the larger of the zygomatics', which are
//                 smoothed harder, ActivationFilter::ControlStrength) is
//                 reported beside it
//
// Units: ms, ranges. Thread-safety: functions of their arguments.
#pragma once

#include <array>
#include <cstdint>

#include "common/codec/motor_recording.h"
#include "sender/map/activation_filter.h"

namespace mimic {

inline constexpr double kStillBand = 0.03;

struct SmoothingReport {
  int64_t still_samples = 0;  // (control, frame) pairs judged still
  double raw_still_jitter = 0;
  double smoothed_still_jitter = 0;
  double still_jitter_ratio = 1;  // smoothed / raw (1 without still frames)
  double jaw_lag_ms = 0, lid_left_lag_ms = 0, lid_right_lag_ms = 0;
  double added_lag_ms = 0;  // the largest of the three
  double smile_lag_ms = 0;  // the larger of the two zygomatics'
  // Every control's lag, the same way (0 for a control that never moves).
  std::array<double, kNumControls> lag_ms{};
};

// The recording through the filter, frame by frame (frame numbers and
// times kept).
MotorRecording SmoothRecording(const MotorRecording& raw, const ActivationFilterOptions& options);

// `smoothed` must have the frames of `raw`, in order.
SmoothingReport MeasureSmoothing(const MotorRecording& raw, const MotorRecording& smoothed);

}  // namespace mimic
