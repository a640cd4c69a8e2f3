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
// Cost: the observer's detector and shape predictor on the calling thread,
// 42–46 ms a frame on franck.mp4 on the project's 2-core machine under load
// (docs/perception.md): more than a 24 fps frame interval, so a stream
// falls behind real time.
//
// Thread-safety: not thread-safe; one owner (the frame loop).
#pragma once

#include <memory>

#include <opencv2/core.hpp>

#include "common/base/status.h"
#include "common/motor/motor_set.h"
#include "sender/calib/landmark_teacher.h"

namespace mimic {

class LandmarkDetector;

// The blend of one frame (pure; see header comment).
MotorVector BlendWithTeacher(const MotorVector& views, const TeacherFit& fit, double weight,
                             double max_rms_iod);

class TeacherBlend {
 public:
  // `teacher` carries the identity fitted at calibration.
  static StatusOr<std::unique_ptr<TeacherBlend>> Create(LandmarkTeacher teacher, double weight);
  ~TeacherBlend();

  // y_views blended with the teacher's fit of `grey` (CV_8UC1).
  MotorVector Blend(const cv::Mat& grey, const MotorVector& views);

  int64_t frames_fitted() const { return fitted_; }

 private:
  TeacherBlend(LandmarkTeacher teacher, std::unique_ptr<LandmarkDetector> detector, double weight);

  LandmarkTeacher teacher_;
  std::unique_ptr<LandmarkDetector> detector_;
  double weight_;
  int64_t fitted_ = 0;
};

}  // namespace mimic
