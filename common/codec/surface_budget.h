// SurfaceBudget: what the motor encoder needs to keep the decoded face
// within the perceptual bound jointly over all face controls
// (docs/bitstream.md, "Perceptual bound"). The codec links no face model,
// so the budget is built outside it (sender/bitrate/surface_budget.h, from
// the face model's muscle basis); only the encoder reads it, and what it
// chooses is coded like any other value: the decoder never needs it.
//
// For input activations x and decoded ones x^, the face surface moves by
//   linear:  E(v) = |sum_c (x^_c - x_c) F_c(v)|     F_c(v): mm per unit of
//            control c at vertex v (exact for the muscles, whose tissue
//            response is linear; jaw and lids are rotations: there F_c
//            is the largest local response, so the form bounds the
//            rotation's)
//            or, at an `absolute` vertex (where the rotations of several
//            controls combine in ways a sum of fields does not follow, the
//            eyelids), sum_c |x^_c - x_c| |F_c(v)|
//   exact:   max over vertices |p_v(x^) - p_v(x)|, both faces settled
// The encoder keeps max_v E(v) within `bound_mm`, and accepts a frame's
// values only when the exact error, if given, is within it as well.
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
  // Optional, per face control: for a control whose response turns as it
  // moves (the jaw, a rotation), its field about K operating points:
  // field_bins[c][k] is F_c about x_c = min_c + (k + 1/2) / K of its range,
  // K = field_bins[c].size(), and replaces fields[c] for an input in that
  // K-th of the range.
  std::array<std::vector<std::vector<Entry>>, kNumMuscles> field_bins;
  // Per face control, max over vertices (and bins) of |F_c(v)|: mm per unit.
  std::array<double, kNumMuscles> gain_mm{};
  // Per vertex (empty: none): 1 where the linear form sums magnitudes.
  std::vector<uint8_t> absolute;
  double bound_mm = 0.25;
  // The error as the benchmark measures it (input, decoded) -> mm; unset:
  // the linear form alone decides.
  std::function<double(const MotorVector&, const MotorVector&)> exact_error_mm;
};

}  // namespace mimic
