// Named facial expressions as motor vectors: the presets the contact sheet
// shows and calibration asks the user to mimic. Muscle activations in
// [0, 1]; head pose is neutral in every preset.
//
// Thread-safety: immutable data; safe from any thread.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include "common/motor/motor_set.h"

namespace mimic {

struct Expression {
  std::string_view name;
  std::string_view description;
  MotorVector y;
};

// All presets, "neutral" first. Names: neutral, smile, surprise, frown,
// jaw_open, blink_left, blink_right, wink, sad, angry, disgust, pucker.
const std::vector<Expression>& Expressions();

// The preset called `name`, if any.
std::optional<MotorVector> FindExpression(std::string_view name);

}  // namespace mimic
