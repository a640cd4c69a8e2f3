#include "sender/calib/teacher_blend.h"

#include <algorithm>
#include <optional>
#include <utility>

#include "sender/observe/frame_observer.h"
#include "sender/observe/landmark_detector.h"

namespace mimic {

double TeacherConfidence(const TeacherFit& fit, double max_rms_iod) {
  if (fit.iod_px <= 0 || !(fit.rms_px >= 0)) return 0.0;
  const double rel = fit.rms_px / (fit.iod_px * max_rms_iod);
  return std::clamp(2.0 - 2.0 * rel, 0.0, 1.0);
}

MotorVector BlendWithTeacher(const MotorVector& views, const MotorVector& taught,
                             double weight_times_confidence) {
  const float w = static_cast<float>(std::clamp(weight_times_confidence, 0.0, 1.0));
  MotorVector y = views;
  for (int i = 0; i < kNumControls; ++i) {
    if (i >= kNumMuscles && i != kHeadRoll && i != kHeadYaw && i != kHeadPitch) continue;
    y[i] = (1 - w) * views[i] + w * taught[i];
  }
  return ClampToRange(y);
}

MotorVector BlendWithTeacher(const MotorVector& views, const TeacherFit& fit, double weight,
                             double max_rms_iod) {
  if (fit.iod_px <= 0 || !(fit.rms_px >= 0)) return views;
  return BlendWithTeacher(views, fit.y,
                          std::clamp(weight, 0.0, 1.0) * TeacherConfidence(fit, max_rms_iod));
}

TeacherBlend::TeacherBlend(std::unique_ptr<FrameObserver> observer, double weight)
    : weight_(weight), observer_(std::move(observer)) {}

TeacherBlend::~TeacherBlend() = default;

StatusOr<std::unique_ptr<TeacherBlend>> TeacherBlend::Create(LandmarkTeacher teacher,
                                                             double weight) {
  if (!(weight >= 0 && weight <= 1)) return InvalidArgument("--teacher-blend must be in [0, 1]");
  MIMIC_ASSIGN_OR_RETURN(std::unique_ptr<LandmarkDetector> detector, LandmarkDetector::Create());
  const double max_rms_iod = teacher.options().max_rms_iod;
  LandmarkFitter fit = [teacher = std::move(teacher),
                        max_rms_iod](const Landmarks& l) -> std::optional<LandmarkFit> {
    const TeacherFit f = teacher.Fit(l);
    if (f.iod_px <= 0 || !(f.rms_px >= 0)) return std::nullopt;  // degenerate points
    return LandmarkFit{f.y, static_cast<float>(TeacherConfidence(f, max_rms_iod))};
  };
  // The loop never waits for it: the worker may yield to the loop.
  auto observer = std::make_unique<FrameObserver>(std::move(detector), std::move(fit),
                                                  ObserverPriority::kLowered);
  return std::unique_ptr<TeacherBlend>(new TeacherBlend(std::move(observer), weight));
}

MotorVector TeacherBlend::Blend(const cv::Mat& grey, const MotorVector& views) {
  std::optional<ObservedFrame> latest = observer_->Latest();
  if (latest && latest->fit) last_fit_ = std::move(latest);  // a frame without a face keeps it
  observer_->Submit(frame_, grey);
  const int64_t frame = frame_++;
  if (!last_fit_ || frame - last_fit_->index > kMaxFitAge) return views;
  return BlendWithTeacher(views, last_fit_->fit->y, weight_ * last_fit_->fit->confidence);
}

int64_t TeacherBlend::frames_fitted() const { return observer_->stats().found; }

}  // namespace mimic
