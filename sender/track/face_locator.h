// FaceLocator: finds the face (and, inside it, the eyes) in a whole frame
// with OpenCV's Haar cascades from Debian's opencv-data, to start tracking
// and to re-acquire the face after it was lost. Slow next to the
// correlation network (milliseconds), so the tracker calls it only then.
//
// Units: pixels of the frame given; roll in radians, clockwise +ve, from
// the line through the two eyes when both are found (0 otherwise).
//
// Thread-safety: not thread-safe (cv::CascadeClassifier keeps scratch).
#pragma once

#include <optional>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/objdetect.hpp>

#include "common/base/status.h"

namespace mimic {

struct FaceDetection {
  cv::Rect face;
  bool eyes_found = false;
  cv::Point2f image_left_eye;   // the subject's right eye
  cv::Point2f image_right_eye;  // the subject's left eye
  float roll = 0.0f;
};

class FaceLocator {
 public:
  // Loads haarcascade_frontalface_default.xml and haarcascade_eye.xml from
  // `cascade_dir`; kNotFound naming the file if one is missing.
  static StatusOr<FaceLocator> Create(
      const std::string& cascade_dir = "/usr/share/opencv4/haarcascades");

  // The largest face at least min_size pixels wide, if any.
  std::optional<FaceDetection> Locate(const cv::Mat& grey, int min_size = 40);

 private:
  FaceLocator() = default;
  cv::CascadeClassifier face_, eyes_;
};

}  // namespace mimic
