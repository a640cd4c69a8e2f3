// FaceModel: the physically based face of paper §4 (Waters-style muscles,
// skin dynamics, jaw, eyelids) driven by the motor vector. Owned by one
// thread; advance it with Step() at a fixed internal time step, or jump to
// a settled expression with Settle() (for presets and contact sheets).
//
// API contract between the face physics and its users (renderer, synthetic
// actor, calibration). The equations are documented where they live:
// muscles.h (Waters 1987 linear and sphincter muscles), skin_dynamics.h
// (linearised layered mass-spring, backward Euler, and why),
// face_model.cc (jaw rotation about the condyle axis, eyelid rotations
// about the eye centre), face_geometry.h (the generated mesh); overview
// and measured numbers in docs/face-model.md.
//
// Units: millimetres (head frame of face_mesh.h), seconds, activations in
// [0, 1].
//
// Thread-safety: not thread-safe; one owner.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "common/face/face_mesh.h"
#include "common/motor/motor_set.h"

namespace mimic {

struct FaceGeometry;  // common/face/face_geometry.h
struct VertexLabel;   // common/face/face_geometry.h

// Proportions of the generated face (Parke-style conformation parameters).
// 1.0 = the default adult face; each stays valid over [0.8, 1.2].
struct Conformation {
  float face_width = 1.0f;   // the head's width
  float eye_spacing = 1.0f;  // the eyes' distance from the midline
  float nose_length = 1.0f;  // nasion to nose tip, as a share of the mid-face
  float mouth_width = 1.0f;
  float jaw_size = 1.0f;     // the lower face's height, mouth to chin
  float face_height = 1.0f;  // the mid-face's height, under the eyes to the mouth
  float jaw_width = 1.0f;    // the lower face's width, from the cheeks down
  float nose_width = 1.0f;   // the alae's spread
  // The eye as a whole about its centre: the palpebral fissure's width and
  // height, the eyeball, the lid shell and the socket (the iris keeps its
  // size, so a larger eye shows more sclera).
  float eye_size = 1.0f;
  float lip_thickness = 1.0f;  // the vermilion's height, upper and lower lip
  // The brows' height above the eye line (hair, ridge and the brow
  // muscles' insertions move together): 1 ± 0.2 is ± 3.6 mm.
  float brow_height = 1.0f;
};

// The parameters in a fixed order (the shape fit's, sender/appearance), and
// their names for logs.
inline constexpr std::array<float Conformation::*, 11> kConformationParams = {
    &Conformation::face_width,    &Conformation::eye_spacing, &Conformation::nose_length,
    &Conformation::mouth_width,   &Conformation::jaw_size,    &Conformation::face_height,
    &Conformation::jaw_width,     &Conformation::nose_width,  &Conformation::eye_size,
    &Conformation::lip_thickness, &Conformation::brow_height};
inline constexpr int kNumConformationParams = static_cast<int>(kConformationParams.size());
inline constexpr std::array<const char*, kNumConformationParams> kConformationParamNames = {
    "face width", "eye spacing", "nose",     "mouth", "jaw",        "face height",
    "jaw width",  "nose width",  "eye size", "lips",  "brow height"};
// The fields' own names, for flags (mimic-face --shape).
inline constexpr std::array<const char*, kNumConformationParams> kConformationParamFields = {
    "face_width", "eye_spacing", "nose_length", "mouth_width",   "jaw_size",   "face_height",
    "jaw_width",  "nose_width",  "eye_size",    "lip_thickness", "brow_height"};

class FaceModel {
 public:
  explicit FaceModel(const Conformation& conformation = {});
  ~FaceModel();
  FaceModel(FaceModel&&) noexcept;
  FaceModel& operator=(FaceModel&&) noexcept;

  // Sets the activations the muscles pull toward; takes effect through the
  // tissue dynamics over the following Steps. Values are clamped to range.
  // Head-pose controls are ignored here (the renderer applies pose).
  void SetActivations(const MotorVector& y);

  // Advances simulated time by `seconds` using the fixed internal step
  // (time that does not fill a step carries over to the next call).
  void Step(double seconds);

  // Puts the skin in static equilibrium for `y` (no dynamics), e.g. to show
  // a preset. Equivalent to a long Step with activations y.
  void Settle(const MotorVector& y);

  // The rest-to-current surface, with normals recomputed (lazily: the
  // first call after Step/Settle rebuilds it; valid until the next one).
  const FaceMesh& mesh() const;
  // The undeformed surface (Y = 0).
  const FaceMesh& rest_mesh() const;

  // Fixed internal time step of the dynamics, in seconds.
  double time_step() const;

  // --- Additions beyond the original contract ---

  // The generated geometry: per-vertex labels (area, motor region, side),
  // attachments, mirror map (x -> -x partner of each vertex), landmarks.
  const FaceGeometry& geometry() const;
  // Per-vertex anatomical labels (same as geometry().labels).
  const std::vector<VertexLabel>& labels() const;
  // The clamped activations currently pulled toward (pose zeroed).
  const MotorVector& activations() const;
  // Simulated time advanced so far (whole internal steps), seconds.
  double simulated_time() const;

  // Settled displacement of every vertex (mm, rest -> deformed) when
  // `control` alone is at 1 and every other face control is at rest. For
  // the muscles this is exactly linear in the activation (the tissue model
  // is linear); jaw and lids are rotations, so their fields are the
  // displacement at full activation. Does not change the model's state.
  // `control` must be a face control (< kNumMuscles).
  std::vector<Eigen::Vector3f> MuscleDisplacementField(int control) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mimic
