// FitShape: the conformation (common/face/face_model.h) and weak-perspective
// pose that put the generated head's landmarks (sender/calib/
// model_landmarks.h) on a person's observed neutral landmarks.
//
//   u_k = s · Π · R(roll, yaw, pitch) · r_k(c) + t      (image px)
//
// the landmark teacher's projection (landmark_teacher.h) of the rest
// face's landmark k under conformation c. r_k(c) is taken as linear in c
// about the default head (finite differences of BuildFaceGeometry, one
// build a parameter: the builder moves the landmarks smoothly over
// [0.8, 1.2]), and Σ_k |u_k − q_k|² + λ Σ_j (c_j − 1)² is minimised by
// damped Gauss-Newton over the 6 pose and 5 shape parameters, c clamped
// to [0.8, 1.2]. The prior λ keeps a parameter the landmarks barely see at
// the default. Points: all 68, the jaw line beside the chin (0–5, 11–16)
// at half weight: it lies on the silhouette, where the model's points are
// approximate, but it is what gives the face its width.
//
// Units: pixels (observed), mm (model), radians.
// Thread-safety: pure functions.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "common/face/face_model.h"
#include "sender/calib/model_landmarks.h"
#include "sender/observe/landmarks.h"

namespace mimic {

struct ShapeFit {
  Conformation conformation;
  double scale_px_per_mm = 1, roll = 0, yaw = 0, pitch = 0;
  Eigen::Vector2d translation_px = Eigen::Vector2d::Zero();
  // Where each model landmark lands with this fit, image px.
  std::array<Eigen::Vector2d, kNumModelLandmarks> projected{};
  double rms_px = 0;  // over the fitted points
  double iod_px = 0;  // observed |p36 − p45|
};

// Whether landmark k takes part in the fit (and in the texture's warp),
// and its weight.
bool ShapeFitUses(int k);
double ShapeFitWeight(int k);

// `initial_*`: a starting pose (the teacher's fit of the frame, absolute:
// its usual yaw and pitch added back); scale and shift start from a
// similarity fit on the eye corners and nose.
ShapeFit FitShape(const Landmarks& observed, double initial_roll, double initial_yaw,
                  double initial_pitch);

}  // namespace mimic
