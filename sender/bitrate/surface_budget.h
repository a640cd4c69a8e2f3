// The perceptual bound as a SurfaceBudget for the motor encoder
// (common/codec/surface_budget.h), from the face model: the displacement
// field of every muscle; for the jaw, its local response about ten points
// of its range; for the lids, the largest local response over their range
// (finite differences), summed by magnitude at the lids' own vertices. The
// linear form then bounds the settled face's error (SurfaceErrorMeter, the
// benchmark's measure); it keeps 1 % under the bound for the rounding
// beside. mimic-send and mimic-bitrate both use it.
//
// Cost: once, ~170 static solves of the face; then only the encoder's
// sparse sums (codec_bench's codec.sender_encode_us). With `exact`, two
// more solves a frame.
//
// Units: mm. Thread-safety: the budget's exact error owns a face model:
// one encoder at a time.
#pragma once

#include <memory>

#include "common/codec/surface_budget.h"

namespace mimic {

inline constexpr double kSurfaceBoundMm = 0.25;

// `exact`: also check every frame with SurfaceErrorMeter (mimic-send leaves
// it off; mimic-bitrate --exact-check measures what it would change).
std::shared_ptr<const SurfaceBudget> MakeSurfaceBudget(double bound_mm = kSurfaceBoundMm,
                                                       bool exact = false);

}  // namespace mimic
