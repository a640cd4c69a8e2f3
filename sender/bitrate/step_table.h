// The perceptual quantiser table (docs/bitstream.md, "Perceptual bound"):
// from the face model's muscle basis, how many millimetres of surface
// motion a unit of each control causes, and the quantiser steps and dead
// zones that follow from the bound. The codec cannot depend on the face
// model (common/codec links no face), so the table is generated here by
// `mimic-steps` and committed as constants in common/codec/perceptual_steps.h;
// step_table_test recomputes it from the model and fails when they differ.
//
//   gain_c  = max over vertices |field_c(v)|, mm per unit of activation
//             (FaceModel::MuscleDisplacementField: exact for the muscles,
//             whose tissue response is linear; the displacement at full
//             closure or opening for the jaw and the lids)
//   L_c     = clamp(ceil(range_c · gain_c / kStepMm), kMinLevels, kMaxLevels)
//             so one step moves no vertex more than kStepMm
//   dz_c    = kDeadZoneMm / gain_c (activation units): the encoder keeps
//             the predicted value while the input is this close to it
// Head pose (not in the face model; the renderer moves the head rigidly)
// keeps the default 128 steps and no dead zone.
//
// Units: mm; activations. Thread-safety: functions of their arguments.
#pragma once

#include <array>
#include <string>

#include "common/motor/motor_set.h"

namespace mimic {

// 0.25 mm since bitstream 4: with the surface budget sharing the bound
// between the controls, coarser steps cost fewer bits up to where the
// nearest levels of overlapping controls add up past it (0.3 mm: 0.2512 mm
// on the recordings; docs/bitstream.md, "Perceptual bound").
inline constexpr double kStepMm = 0.25;
// Beyond half a step (0.125 mm), or the dead zone would change nothing.
// It only acts without a surface budget, where errors of controls that
// move the same vertices add up past the bound (docs/bitstream.md).
inline constexpr double kDeadZoneMm = 0.15;

struct StepTable {
  std::array<double, kNumControls> gain_mm{};  // 0 for pose
  std::array<int, kNumControls> levels{};
  std::array<double, kNumControls> dead_zone{};
};

// From the default face (Conformation{}).
StepTable ComputeStepTable();

// The C++ header common/codec/perceptual_steps.h holding `table`.
std::string StepTableHeader(const StepTable& table);

}  // namespace mimic
