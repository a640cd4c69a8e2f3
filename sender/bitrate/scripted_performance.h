// A scripted facial performance: a deterministic motor trajectory for
// measuring the codec (the committed benchmark trajectory
// tests/data/performance_60s.mimicrec is this generator's output with the
// default options).
//
// What it plays, all in motor-vector units (activations in [0, 1], pose as
// in motor_set.h):
//   - speech: jaw_open and the lip muscles follow a syllable oscillator
//     whose rate wanders between 3 and 5 Hz, with a random opening per
//     syllable and pauses between phrases;
//   - blinks: both upper lids close and reopen (~100 ms down, ~150 ms up)
//     at intervals drawn uniformly from [2, 6] s;
//   - expressions: every 5 s the face eases (over 0.4 s) into the next
//     expression from {neutral, smile, surprise, frown}, each a fixed
//     combination of the muscle controls;
//   - head: continuous small motion (sums of slow sinusoids, a few
//     hundredths of the image in translation, a few degrees in rotation);
//   - tracker-like jitter with standard deviation `jitter_sigma` (0.01 in
//     activation units; scaled by each control's range for pose) added to
//     every control, then clamped to the control's range. The jitter is
//     what a tracker's estimate of a still face does from frame to frame;
//     `jitter_correlation` is its frame-to-frame correlation (AR(1)
//     coefficient: 0 = independent per frame).
//
// Random numbers come from std::mt19937_64 (fully specified by the C++
// standard) through our own uniform and Box-Muller transforms, so a seed
// gives the same trajectory on every platform.
//
// Thread-safety: a function of its arguments.
#pragma once

#include <cstdint>

#include "common/codec/motor_recording.h"

namespace mimic {

struct PerformanceOptions {
  double duration_s = 60.0;
  double frame_rate = 30.0;
  uint64_t seed = 1;
  double jitter_sigma = 0.01;
  double jitter_correlation = 0.0;
  Micros start_time_us = 1'000'000'000;  // a plausible monotonic-clock origin
};

MotorRecording GeneratePerformance(const PerformanceOptions& options);

}  // namespace mimic
