#include "sender/map/face_loss_easing.h"

#include <algorithm>
#include <cmath>

namespace mimic {

FaceLossEasing::FaceLossEasing(FaceLossEasingOptions options)
    : options_(options), held_(NeutralMotorVector()) {
  options_.hold_frames = std::max(1, options_.hold_frames);
  options_.ease_us = std::max<Micros>(1, options_.ease_us);
}

MotorVector FaceLossEasing::Next(const std::optional<MotorVector>& mapped, Micros t) {
  if (mapped) {
    missed_ = 0;
    held_ = *mapped;
    return held_;
  }
  if (missed_ < options_.hold_frames) {
    if (++missed_ < options_.hold_frames) return held_;
    lost_at_ = t;  // this frame makes it a loss: easing starts here
  }
  const double u = std::clamp(static_cast<double>(t - lost_at_) / options_.ease_us, 0.0, 1.0);
  const float keep = static_cast<float>(0.5 * (1.0 + std::cos(M_PI * u)));
  const MotorVector neutral = NeutralMotorVector();
  return neutral + keep * (held_ - neutral);
}

}  // namespace mimic
