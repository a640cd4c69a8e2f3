#include "sender/calib/teacher_blend.h"

#include <algorithm>

#include "sender/observe/landmark_detector.h"

namespace mimic {

MotorVector BlendWithTeacher(const MotorVector& views, const TeacherFit& fit, double weight,
                             double max_rms_iod) {
  if (fit.iod_px <= 0 || !(fit.rms_px >= 0)) return views;
  const double rel = fit.rms_px / (fit.iod_px * max_rms_iod);
  const double confidence = std::clamp(2.0 - 2.0 * rel, 0.0, 1.0);
  const float w = static_cast<float>(std::clamp(weight, 0.0, 1.0) * confidence);
  MotorVector y = views;
  for (int i = 0; i < kNumControls; ++i) {
    if (i >= kNumMuscles && i != kHeadRoll && i != kHeadYaw && i != kHeadPitch) continue;
    y[i] = (1 - w) * views[i] + w * fit.y[i];
  }
  return ClampToRange(y);
}

TeacherBlend::TeacherBlend(LandmarkTeacher teacher, std::unique_ptr<LandmarkDetector> detector,
                           double weight)
    : teacher_(std::move(teacher)), detector_(std::move(detector)), weight_(weight) {}

TeacherBlend::~TeacherBlend() = default;

StatusOr<std::unique_ptr<TeacherBlend>> TeacherBlend::Create(LandmarkTeacher teacher,
                                                             double weight) {
  if (!(weight >= 0 && weight <= 1)) return InvalidArgument("--teacher-blend must be in [0, 1]");
  MIMIC_ASSIGN_OR_RETURN(std::unique_ptr<LandmarkDetector> detector, LandmarkDetector::Create());
  return std::unique_ptr<TeacherBlend>(
      new TeacherBlend(std::move(teacher), std::move(detector), weight));
}

MotorVector TeacherBlend::Blend(const cv::Mat& grey, const MotorVector& views) {
  const std::optional<Landmarks> seen = detector_->Detect(grey);
  if (!seen) return views;
  ++fitted_;
  return BlendWithTeacher(views, teacher_.Fit(*seen), weight_, teacher_.options().max_rms_iod);
}

}  // namespace mimic
