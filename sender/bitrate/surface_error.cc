#include "sender/bitrate/surface_error.h"

#include <algorithm>

#include "common/face/face_geometry.h"

namespace mimic {

SurfaceErrorMeter::SurfaceErrorMeter() {
  const FaceGeometry& g = face_.geometry();
  lid_.resize(g.attachment.size());
  for (size_t v = 0; v < g.attachment.size(); ++v) {
    lid_[v] = g.attachment[v] == Attachment::kUpperLid || g.attachment[v] == Attachment::kLowerLid;
  }
}

SurfaceError SurfaceErrorMeter::Measure(const MotorVector& reference, const MotorVector& decoded) {
  if (!have_reference_ || reference != reference_input_) {
    face_.Settle(reference);
    reference_ = face_.mesh().positions;
    reference_input_ = reference;
    have_reference_ = true;
  }
  face_.Settle(decoded);
  const std::vector<Eigen::Vector3f>& p = face_.mesh().positions;
  SurfaceError e;
  for (size_t v = 0; v < p.size(); ++v) {
    const double d = (p[v] - reference_[v]).norm();
    e.vertex_mm = std::max(e.vertex_mm, d);
    if (lid_[v]) e.lid_mm = std::max(e.lid_mm, d);
  }
  return e;
}

}  // namespace mimic
