// SurfaceBudget: what the motor encoder needs to keep the decoded face
// within the perceptual bound jointly over all face controls
// (docs/bitstream.md, "Perceptual bound"). The codec links no face model,
// so the budget is built outside it (sender/bitrate/surface_budget.h, from
// the face model's muscle basis); only the encoder reads it, and what it
// chooses is coded like any other value: the decoder never needs it.
//
// For input activations x and decoded ones x^, the face surface moves by
//   linear:  E(v) = sum_c (x^_c - x_c) F_c(v)     F_c(v): mm per unit of
//            control c at vertex v (exact for the muscles, whose tissue
//            response is linear; jaw and lids are rotations, linearised)
//   exact:   max over vertices |p_v(x^) - p_v(x)|, both faces settled
// The encoder searches with the linear form (cheap: sparse fields) and
// accepts a frame's values only when the exact error, if given, is within
// `bound_mm` as well.
//
// Units: millimetres; activations in control units. Thread-safety: a
// value, except that `exact_error_mm` may keep state (a face model): one
// encoder uses it at a time.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "common/motor/motor_set.h"

namespace mimic {

struct SurfaceBudget {
  struct Entry {
    int32_t vertex;  // in [0, vertex_count)
    float d[3];      // mm per unit of the control
  };
  int32_t vertex_count = 0;
  // Per face control, the vertices it moves; empty: not on the surface
  // (the control keeps its per-control dead zone).
  std::array<std::vector<Entry>, kNumMuscles> fields;
  // Per face control, max over vertices of |F_c(v)|: mm per unit.
  std::array<double, kNumMuscles> gain_mm{};
  double bound_mm = 0.25;
  // The error as the benchmark measures it (input, decoded) -> mm; unset:
  // the linear form alone decides.
  std::function<double(const MotorVector&, const MotorVector&)> exact_error_mm;
};

}  // namespace mimic
