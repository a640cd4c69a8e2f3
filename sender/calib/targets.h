// Calibration target expressions by name: the motor vectors a user is
// asked to mimic (model-driven calibration) and that `--segment` labels
// refer to. A small built-in set covers the expressions the paper trains
// (neutral, smile, surprise) and the ones the decoupled regions need
// (blinks, winks, jaw, frown); any other target is spelled out as
// "name=control:value,control:value" with control names from the motor
// set (common/motor/motor_set.h).
//
// Units: activations in [0, 1]. Thread-safety: pure functions.
#pragma once

#include <string>
#include <vector>

#include "common/base/status.h"
#include "sender/calib/examples.h"
#include "sender/calib/session.h"

namespace mimic {

// The built-in target called `name`, or kNotFound listing the known ones.
StatusOr<CalibrationTarget> BuiltinTarget(const std::string& name);
std::vector<std::string> BuiltinTargetNames();

// Parses "name=control:value,..." (values in the control's range).
StatusOr<CalibrationTarget> ParseTarget(const std::string& spec);

// A recording's `--segment` labels resolved to targets: one target per
// distinct label, in order of first appearance; target_of[i] indexes
// `targets` for segments[i] (sorted by start, checked not to overlap).
struct ResolvedSegments {
  std::vector<LabelledSegment> segments;
  std::vector<CalibrationTarget> targets;
  std::vector<int> target_of;
  // Index into `targets` of the frame captured at t seconds, or -1.
  int TargetAt(double t_s) const;
};

// Parses each "A-Bs=LABEL" text (session.h) and resolves LABEL among
// `defined` first, then the built-in targets. No texts: an empty result
// (user-driven). Errors: a bad segment, overlapping segments, an unknown
// label.
StatusOr<ResolvedSegments> ResolveSegments(const std::vector<std::string>& texts,
                                           const std::vector<CalibrationTarget>& defined = {});

}  // namespace mimic
