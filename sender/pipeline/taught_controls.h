// The controls the sender streams from the landmark teacher's fit rather
// than from the views' read-out, when a fit is at hand: slow controls the
// views do not separate, measured on the real clips against the observer
// (sender side, docs/perception.md): head yaw and pitch (the full face's
// read-out barely moves: cap12 streamed yaw at 0.004 rad standard
// deviation, the teacher's fits 0.08) and the smile (cap13's mouth views
// read it at -0.2).
#pragma once

#include <array>

#include "common/motor/motor_set.h"

namespace mimic {

inline constexpr std::array<int, 4> kTaughtControls = {kHeadYaw, kHeadPitch, kZygomaticMajorL,
                                                       kZygomaticMajorR};

}  // namespace mimic
