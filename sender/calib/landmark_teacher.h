// LandmarkTeacher: the motor vector that makes the face model look like an
// observed face, landmark by landmark. It labels calibration frames (and,
// during a call, newly learned views) so that the correlation network's
// view scores can be mapped to activations the person really made.
//
// Model of a frame (68 points k, dlib's numbering; model_landmarks.h):
//
//   P_k(a)  = r_k + δ_k + Σ_j a_j D_jk          (head frame, mm)
//   u_k     = s · Π · R(roll, yaw, pitch) · P_k(a) + t   (image, px)
//
// r_k the rest face's landmark, D_jk its displacement per unit activation
// of face control j (the muscles are linear in the activation; the jaw and
// lids are rotations, taken at full activation: a secant), δ_k the
// person's own face shape relative to the model (x, y only; see below),
// Π = [[1,0,0],[0,−1,0]] (image y points down), R = Rz(−roll) Ry(yaw)
// Rx(pitch) as the renderer poses the head (common/render/camera.h: roll
// > 0 clockwise in the image, yaw > 0 turns the face toward the viewer's
// right, pitch > 0 tips the nose down), s px/mm, t px: weak perspective.
//
// Per frame it minimises Σ_k w_k |u_k − q_k|² over the pose (s, roll, yaw,
// pitch, t) and the activations together: Gauss-Newton steps, each the
// bounded least-squares solution of the linearised problem (0 ≤ a_j ≤ 1,
// bounded_lsq.h; the pose unbounded), from a frontal similarity fit on the
// nose and eye corners; the jaw-line points 0–16
// lie on the silhouette, which depends on yaw, so only the chin (6–10)
// takes part.
//
// Identity (FitIdentity): a person's neutral face is not the model's. Over
// a set of frames, δ is the per-landmark median of what the fitted model
// leaves unexplained, with its similarity part (scale, rotation, shift)
// removed so it cannot trade off against the pose; fit, re-estimate, three
// times. Activations are bounded below by 0, and what the controls hold
// in the person's most neutral frames (the tenth whose fitted expression
// moves the landmarks least; their median, capped: lips never rest apart,
// lids never rest more than a third closed) is moved into δ, so a person's
// narrower eyes or narrower mouth are not read as an expression. Their usual
// yaw and pitch (medians) are subtracted from every fit: straight ahead
// for them is zero. For the jaw and lids, rotations with an end stop, the
// absorbed share also shortens the field: the person's lid fully closed
// is activation 1, as it is on the model.
//
// Units: pixels (observed), mm (model), radians, activations in [0, 1].
// Thread-safety: a value after construction; Fit is const.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "common/base/status.h"
#include "common/motor/motor_set.h"
#include "sender/calib/model_landmarks.h"
#include "sender/observe/landmarks.h"

namespace mimic {

struct TeacherOptions {
  int rounds = 10;          // Gauss-Newton steps per frame
  int identity_rounds = 3;  // FitIdentity: fit, re-estimate δ
  double ridge = 1e-3;      // bounded LSQ ridge, relative (bounded_lsq.h)
  // A fit whose RMS residual exceeds this fraction of the interocular
  // distance is not trusted as a label (an occluded or misdetected face).
  double max_rms_iod = 0.08;
};

struct TeacherFit {
  MotorVector y = NeutralMotorVector();  // face controls and roll/yaw/pitch
  double scale_px_per_mm = 0;
  Eigen::Vector2d translation_px = Eigen::Vector2d::Zero();
  double rms_px = 0;     // weighted RMS residual
  double iod_px = 0;     // observed interocular distance |p36 − p45|
  bool trusted = false;  // rms_px ≤ max_rms_iod · iod_px
};

// What FitIdentity learns of a person, to keep in a profile: their face
// shape δ, usual head pose and each control's share of its field.
struct TeacherIdentity {
  Eigen::Matrix<double, 3, kNumModelLandmarks> delta =
      Eigen::Matrix<double, 3, kNumModelLandmarks>::Zero();
  double usual_yaw = 0, usual_pitch = 0;
  std::array<double, kNumMuscles> field_scale{};
};

class LandmarkTeacher {
 public:
  LandmarkTeacher(LandmarkBasis basis, const TeacherOptions& options = {});

  // Fits one frame with the current identity.
  TeacherFit Fit(const Landmarks& observed) const;

  // Estimates the identity δ over `frames` (those without landmarks are
  // skipped) and returns every frame's fit with it; frames without
  // landmarks get an untrusted neutral fit.
  std::vector<TeacherFit> FitIdentity(const std::vector<std::optional<Landmarks>>& frames);

  // δ (x, y, 0) per landmark, mm.
  const Eigen::Matrix<double, 3, kNumModelLandmarks>& identity() const { return identity_; }
  const LandmarkBasis& basis() const { return basis_; }
  const TeacherOptions& options() const { return options_; }
  // The person's usual yaw and pitch (radians), subtracted from every fit's.
  double usual_yaw() const { return usual_yaw_; }
  double usual_pitch() const { return usual_pitch_; }

  // The person as FitIdentity left them, and back (a profile's teacher):
  // kInvalidArgument for a δ over 50 mm, a pose over 1 rad or a field
  // share outside [0, 1], non-finite values included.
  TeacherIdentity person() const;
  Status SetPerson(const TeacherIdentity& person);

 private:
  LandmarkBasis basis_;
  TeacherOptions options_;
  Eigen::Matrix<double, 3, kNumModelLandmarks> identity_;
  Eigen::Matrix<double, 1, kNumModelLandmarks> weight_;
  double usual_yaw_ = 0, usual_pitch_ = 0;
  // Per control, the share of its field this person's range spans.
  std::array<double, kNumMuscles> field_scale_{};
};

}  // namespace mimic
