// SurfaceErrorMeter: the coding error where a viewer sees it — how far the
// face surface of the decoded activations lies from that of the un-coded
// ones, in millimetres of the face model (common/face, head frame).
//
// For a frame with un-coded activations y and decoded ŷ, both faces are put
// in static equilibrium (FaceModel::Settle: muscles, skin, jaw and lids),
// and
//   vertex error = max over vertices v      |p_v(ŷ) − p_v(y)|
//   lid error    = max over eyelid vertices |p_v(ŷ) − p_v(y)|   (the upper
//                  and lower lids' kinematic vertices: at least the error of
//                  the eye's aperture at any point along it)
// Head pose is not part of the face model (the renderer moves the whole
// head rigidly) and is left out; its controls keep their own bound
// (docs/bitstream.md, "Perceptual bound").
//
// The reference face is kept between calls: measuring several decodings of
// one input settles it once.
//
// Units: millimetres. Thread-safety: not thread-safe (owns a FaceModel).
#pragma once

#include <vector>

#include "common/face/face_model.h"

namespace mimic {

struct SurfaceError {
  double vertex_mm = 0;
  double lid_mm = 0;
};

class SurfaceErrorMeter {
 public:
  SurfaceErrorMeter();
  SurfaceError Measure(const MotorVector& reference, const MotorVector& decoded);

 private:
  FaceModel face_;
  std::vector<bool> lid_;
  bool have_reference_ = false;
  MotorVector reference_input_;
  std::vector<Eigen::Vector3f> reference_;
};

}  // namespace mimic
