// The landmark-taught read-out: a region's view scores mapped linearly to
// the controls it drives, fitted to teacher labels (calibration,
// calibrator_taught.cc; views learned during the call, sender/learn).
//
//   y = a_0 + A x,   min Σ_i |y_i − a_0 − A x_i|² + λ n |A|²   (no ridge on a_0)
//
// then, per output, its swing is restored: least squares from scores that
// only partly explain an expression shrinks toward the mean (at r = 0.8
// the fit's spread is 0.8 of the labels'), so a blink the views see read
// 0.4-0.5 where the teacher said 0.9, under the 0.5 that closes an eye.
// Each output's deviation from its mean is scaled by sd(labels) / sd(fit)
// over the rows, at most `max_gain` (noise grows with it; 1 = plain
// ridge). The mean over the rows is unchanged.
//
// Returned as an Rbf with no radial part (one centre, zero weight) so
// profiles, the mapper and the codec see an ordinary interpolator.
//
// Units: x scores in [-1, 1]; y activations (or radians for head yaw and
// pitch). Thread-safety: pure functions.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "common/base/status.h"
#include "common/motor/motor_set.h"
#include "sender/map/mapper.h"
#include "sender/map/rbf.h"

namespace mimic {

// What a region's taught read-out drives: its face controls, and for the
// full face (which drives none when decoupled) head yaw and pitch, read
// from how the face's views match.
std::vector<int> TaughtOutputs(FaceRegion region, Coupling coupling);

// y's entries at `outputs`, in that order.
Eigen::VectorXf RestrictToOutputs(const MotorVector& y, const std::vector<int>& outputs);

// Ridge fit over the rows of x (n × d) and y (n × m); `ridge` is λ, per
// row; each output's swing restored up to `max_gain` (above). kInternal
// when the system is singular (n = 0 included).
StatusOr<Rbf> FitLinearReadout(const RowMatrixXf& x, const RowMatrixXf& y, double ridge,
                               double max_gain = 1.0);

}  // namespace mimic
