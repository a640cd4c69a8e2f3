// FaceLossEasing: what the sender streams while it has no face to map. The
// mapper has no output for a frame without a usable face; holding the last
// expression would leave the far face frozen mid-word (mouth open, eyes
// shut) for as long as the person is out of view. Instead:
//
//   - a frame with a usable face: the mapper's vector, as is (also when
//     the face comes back: the far face follows at once);
//   - fewer than hold_frames frames in a row without one: the last usable
//     vector, held (one dropped frame is not a loss);
//   - from the hold_frames-th such frame on (lost() is then true): from
//     that held vector h to the neutral face n over ease_us, a raised
//     cosine in the time t since easing began,
//         y(t) = n + (h - n) * (1 + cos(pi * min(t, T) / T)) / 2,
//     so the face leaves its expression smoothly and settles at rest.
//
// Units: times in microseconds of stream time (the frame's time in the
// stream, frame number x frame interval, not wall time, so a file streamed
// faster than real time eases over the same frames); activations as in the
// motor vector. Every control eases, head pose included.
//
// Thread-safety: a value; one owner calls Next() once per frame.
#pragma once

#include <optional>

#include "common/base/clock.h"
#include "common/motor/motor_set.h"

namespace mimic {

struct FaceLossEasingOptions {
  int hold_frames = 5;       // frames without a face before easing starts
  Micros ease_us = 500'000;  // from the held expression to neutral
};

class FaceLossEasing {
 public:
  explicit FaceLossEasing(FaceLossEasingOptions options = {});

  // `mapped`: the mapper's output for this frame, or nullopt when the frame
  // had no usable face. `t`: the frame's stream time (non-decreasing).
  MotorVector Next(const std::optional<MotorVector>& mapped, Micros t);

  // True once hold_frames frames in a row had no face, until one has.
  bool lost() const { return missed_ >= options_.hold_frames; }

 private:
  FaceLossEasingOptions options_;
  MotorVector held_;
  int missed_ = 0;
  Micros lost_at_ = 0;
};

}  // namespace mimic
