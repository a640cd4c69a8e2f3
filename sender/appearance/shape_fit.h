// FitShape: the conformation (common/face/face_model.h) and weak-perspective
// pose that put the generated head's landmarks (sender/calib/
// model_landmarks.h) on a person's observed neutral landmarks.
//
//   u_k = s · Π · R(roll, yaw, pitch) · r_k(c) + t      (image px)
//
// the landmark teacher's projection (landmark_teacher.h) of the rest
// face's landmark k under conformation c, where the observer reads it
// (ObservedModelLandmarks). r_k(c) is taken as linear in c (finite
// differences, one build a parameter: the builder moves the landmarks
// smoothly over [0.8, 1.2]), about the default head and then twice more
// about the shape found, and Σ_k w_k |u_k − q_k|² + λ Σ_j (c_j − 1)² is
// minimised by damped Gauss-Newton over the 6 pose parameters and seven of
// the shape's (face width, nose length, mouth width, jaw size and width,
// lip thickness, brow height; shape_fit.cc says why not the others), c
// clamped to [0.8, 1.2]. The lips' outer and inner edges (50–52 against
// 61–63, 56–58 against 65–67) carry the lip thickness, the brows (17–26)
// against the eyes the brow height. The prior λ keeps a parameter the landmarks barely
// see at the default. Points: all 68, the
// jaw line beside the chin (0–5, 11–16) at half weight (w_k): it lies on
// the silhouette, where the observer's reading of the head is the least
// sure, but it is what gives the face its width.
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

// Where the landmark observer reads landmark k on the rendered rest head of
// conformation c (mm, head frame): the model's table point
// (model_landmarks.h) on BuildFaceGeometry(c), moved in x and y by the
// observer's offset (observer_offsets.h).
Eigen::Matrix<double, 3, kNumModelLandmarks> ObservedModelLandmarks(const Conformation& c);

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
