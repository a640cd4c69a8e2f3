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

namespace mimic {

// The built-in target called `name`, or kNotFound listing the known ones.
StatusOr<CalibrationTarget> BuiltinTarget(const std::string& name);
std::vector<std::string> BuiltinTargetNames();

// Parses "name=control:value,..." (values in the control's range).
StatusOr<CalibrationTarget> ParseTarget(const std::string& spec);

}  // namespace mimic
