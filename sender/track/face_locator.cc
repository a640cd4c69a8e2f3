#include "sender/track/face_locator.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace mimic {

StatusOr<FaceLocator> FaceLocator::Create(const std::string& cascade_dir) {
  FaceLocator locator;
  const std::string face = cascade_dir + "/haarcascade_frontalface_default.xml";
  const std::string eyes = cascade_dir + "/haarcascade_eye.xml";
  if (!locator.face_.load(face))
    return NotFound("face cascade " + face + ": cannot load (install opencv-data)");
  if (!locator.eyes_.load(eyes))
    return NotFound("eye cascade " + eyes + ": cannot load (install opencv-data)");
  return locator;
}

std::optional<FaceDetection> FaceLocator::Locate(const cv::Mat& grey, int min_size) {
  if (grey.empty() || grey.type() != CV_8UC1) return std::nullopt;
  std::vector<cv::Rect> faces;
  face_.detectMultiScale(grey, faces, 1.1, 4, 0, cv::Size(min_size, min_size));
  if (faces.empty()) return std::nullopt;
  FaceDetection d;
  d.face = *std::max_element(faces.begin(), faces.end(), [](const cv::Rect& a, const cv::Rect& b) {
    return a.area() < b.area();
  });
  // Eyes: in the upper part of the face box, one on each half.
  const cv::Rect upper(d.face.x, d.face.y + d.face.height / 6, d.face.width, d.face.height / 2);
  std::vector<cv::Rect> eyes;
  eyes_.detectMultiScale(grey(upper & cv::Rect(0, 0, grey.cols, grey.rows)), eyes, 1.1, 3, 0,
                         cv::Size(d.face.width / 8, d.face.width / 8),
                         cv::Size(d.face.width / 3, d.face.width / 3));
  const float mid = 0.5f * d.face.width;
  std::optional<cv::Point2f> left, right;
  float left_area = 0, right_area = 0;
  for (const cv::Rect& e : eyes) {
    const cv::Point2f c(upper.x + e.x + 0.5f * e.width, upper.y + e.y + 0.5f * e.height);
    if (c.x - d.face.x < mid) {
      if (e.area() > left_area) left = c, left_area = static_cast<float>(e.area());
    } else if (e.area() > right_area) {
      right = c, right_area = static_cast<float>(e.area());
    }
  }
  if (left && right) {
    const float roll = std::atan2(right->y - left->y, right->x - left->x);
    // Two detections on one side of a tilted face can fool the halves test;
    // an implausible angle means the pair is not a pair of eyes.
    if (std::abs(roll) < 0.5f) {
      d.eyes_found = true;
      d.image_left_eye = *left;
      d.image_right_eye = *right;
      d.roll = roll;
    }
  }
  return d;
}

}  // namespace mimic
