#include "sender/bitrate/surface_budget.h"

#include <algorithm>

#include "common/face/face_model.h"
#include "sender/bitrate/surface_error.h"

namespace mimic {
namespace {

// Field entries smaller than this fraction of the control's largest are
// left out: at most 24 of them meet at a vertex, so they add under 0.1 % of
// a control's own error to the linear form (the exact check sees all).
constexpr double kFieldCutoff = 1e-5;

}  // namespace

std::shared_ptr<const SurfaceBudget> MakeSurfaceBudget(double bound_mm) {
  auto budget = std::make_shared<SurfaceBudget>();
  budget->bound_mm = bound_mm;
  const FaceModel face;
  for (int c = 0; c < kNumMuscles; ++c) {
    const std::vector<Eigen::Vector3f> field = face.MuscleDisplacementField(c);
    budget->vertex_count = static_cast<int32_t>(field.size());
    double gain = 0;
    for (const Eigen::Vector3f& d : field) gain = std::max(gain, static_cast<double>(d.norm()));
    budget->gain_mm[c] = gain;
    for (size_t v = 0; v < field.size(); ++v) {
      if (gain > 0 && field[v].norm() > kFieldCutoff * gain) {
        budget->fields[c].push_back(
            {static_cast<int32_t>(v), {field[v].x(), field[v].y(), field[v].z()}});
      }
    }
  }
  auto meter = std::make_shared<SurfaceErrorMeter>();
  budget->exact_error_mm = [meter](const MotorVector& input, const MotorVector& decoded) {
    return meter->Measure(input, decoded).vertex_mm;
  };
  return budget;
}

}  // namespace mimic
