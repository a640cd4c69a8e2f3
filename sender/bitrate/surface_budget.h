// The perceptual bound as a SurfaceBudget for the motor encoder
// (common/codec/surface_budget.h): the face model's displacement field of
// every face control as the linear form, and SurfaceErrorMeter (the
// benchmark's own measure) as the exact one, so what the encoder accepts is
// what mimic-bitrate measures. mimic-send and mimic-bitrate both use it.
//
// Cost: the fields once (~60 ms: the face model and 24 static solves), then
// two static solves for each exact check, about one a frame (~1 ms).
//
// Units: mm. Thread-safety: the budget's exact error owns a face model:
// one encoder at a time.
#pragma once

#include <memory>

#include "common/codec/surface_budget.h"

namespace mimic {

inline constexpr double kSurfaceBoundMm = 0.25;

std::shared_ptr<const SurfaceBudget> MakeSurfaceBudget(double bound_mm = kSurfaceBoundMm);

}  // namespace mimic
