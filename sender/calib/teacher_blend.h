// TeacherBlend: the landmark teacher run on every streamed frame and
// blended with the view path's activations — the measured alternative to
// the correlation network alone (issue 13: "a confidence-weighted blend
// with the teacher's own per-frame fit"). Off by default: the view path is
// the product's path; `mimic-send --teacher-blend W` turns this on.
//
//   y = (1 − w c) y_views + w c y_teacher
//
// for the face controls and head roll, yaw and pitch (tx, ty and scale stay
// the tracker's), with w the user's weight in [0, 1] and c the fit's
// confidence: 1 up to half the teacher's trusted residual, falling to 0 at
// it (TeacherOptions::max_rms_iod), 0 when the observer finds no face.
//
// The observer and the fit run on a thread of their own over the latest
// frame (FrameObserver, at lowered priority; an older frame still waiting
// is replaced): its detector and shape predictor take 30–45 ms a frame on
// the project's 2-core machine, more than a frame interval, so a fit
// arrives a frame or two after its frame and the frame loop never waits
// for it. A frame is blended with the
// latest fit when that fit's frame is at most kMaxFitAge frames old;
// otherwise (the worker behind, or no face found lately) with none.
//
// Thread-safety: Blend from one thread (the frame loop); the worker is
// internal.
#pragma once

#include <memory>
#include <optional>

#include <opencv2/core.hpp>

#include "common/base/status.h"
#include "common/motor/motor_set.h"
#include "sender/calib/landmark_teacher.h"
#include "sender/observe/frame_observer.h"

namespace mimic {

// c of the header comment for `fit` (pure).
double TeacherConfidence(const TeacherFit& fit, double max_rms_iod);
// The blend of one frame with a fit's vector at weight w·c (pure).
MotorVector BlendWithTeacher(const MotorVector& views, const MotorVector& taught,
                             double weight_times_confidence);
// The same from the fit itself: BlendWithTeacher(views, fit.y,
// weight · TeacherConfidence(fit, max_rms_iod)).
MotorVector BlendWithTeacher(const MotorVector& views, const TeacherFit& fit, double weight,
                             double max_rms_iod);

class TeacherBlend {
 public:
  static constexpr int64_t kMaxFitAge = 6;  // frames

  // `teacher` carries the identity fitted at calibration.
  static StatusOr<std::unique_ptr<TeacherBlend>> Create(LandmarkTeacher teacher, double weight);
  ~TeacherBlend();
  TeacherBlend(const TeacherBlend&) = delete;
  TeacherBlend& operator=(const TeacherBlend&) = delete;

  // y_views blended with the latest fit (see header comment); hands `grey`
  // (CV_8UC1, copied) to the worker.
  MotorVector Blend(const cv::Mat& grey, const MotorVector& views);

  int64_t frames_fitted() const;

 private:
  TeacherBlend(std::unique_ptr<FrameObserver> observer, double weight);

  double weight_;
  int64_t frame_ = 0;
  std::unique_ptr<FrameObserver> observer_;
  std::optional<ObservedFrame> last_fit_;  // the newest reading with a fit
};

}  // namespace mimic
