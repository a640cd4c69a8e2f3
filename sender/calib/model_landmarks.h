// The face model's 68 landmarks: where on the generated head (face_geometry.h)
// each of dlib's 68 iBUG 300-W points (sender/observe/landmarks.h) lies, so
// that the model can be compared with an observed face point by point.
//
// Each landmark is a point on the rest surface, a barycentric combination
// of three mesh vertices; it moves with them (its displacement is the same
// combination of theirs). The inner-lip points 61–63 / 65–67 are vertices
// of the mouth slit's upper / lower copy, so they part as the lips do.
//
// The table was found by the observer itself: the neutral face rendered at
// 1280×960 (`mimic-face --zoom 2`), dlib's detector and shape predictor run
// on the picture, and each point traced back to the front-most surface
// point under it (the jaw-line points 0–16 lie on the silhouette and are
// approximate). That was done once, by a development harness that is not
// in the repo: nothing regenerates the table or checks it against a
// re-rendered face yet, so a mesh change that renumbers or moves these
// vertices needs the table made again.
//
// Units: mm (head frame of face_mesh.h).
// Thread-safety: immutable data and pure functions.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "common/face/face_mesh.h"
#include "common/motor/motor_set.h"

namespace mimic {

struct MuscleFields;  // sender/calib/user_driven.h

struct SurfacePoint {
  std::array<uint32_t, 3> vertex{};
  std::array<float, 3> weight{};
};

inline constexpr int kNumModelLandmarks = 68;

// The table (see header comment), indexed by dlib's point number.
const std::array<SurfacePoint, kNumModelLandmarks>& ModelLandmarkPoints();

// The landmarks of the rest face and their displacement per unit
// activation of each face control: column k is landmark k, mm.
struct LandmarkBasis {
  Eigen::Matrix<double, 3, kNumModelLandmarks> rest;
  std::array<Eigen::Matrix<double, 3, kNumModelLandmarks>, kNumMuscles> field;
};

// Evaluates a surface point on a vertex array (mesh positions or a field).
Eigen::Vector3f AtSurfacePoint(const SurfacePoint& p, const std::vector<Eigen::Vector3f>& values);

// The basis from the model's rest mesh and muscle fields. A control with an
// empty field (none) gets zeros.
LandmarkBasis MakeLandmarkBasis(const MuscleFields& fields);

}  // namespace mimic
