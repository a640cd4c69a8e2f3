// Landmarks: the independent observer's view of a face — dlib's 68-point
// iBUG 300-W annotation (Sagonas et al. 2013), found by dlib's frontal HOG
// face detector and its ensemble-of-regression-trees shape predictor
// (Kazemi & Sullivan 2014; Debian libdlib-data's model).
//
// Indices are 0-based, as dlib numbers them:
//   0–16 jaw line, 17–21 brow on the image's left (the subject's RIGHT
//   brow), 22–26 the other brow (subject's LEFT), 27–30 nose bridge,
//   31–35 nostrils, 36–41 eye on the image's left (subject's RIGHT eye),
//   42–47 subject's LEFT eye, 48–59 outer lip, 60–67 inner lip
//   (60 and 64 the inner corners, 62 top centre, 66 bottom centre).
// "Left"/"right" in this project are the subject's own sides (motor_set.h).
//
// Units: image pixels, x right, y down, of the frame the points were found
// in.
//
// Thread-safety: a value.
#pragma once

#include <array>

#include <Eigen/Core>

namespace mimic {

inline constexpr int kNumLandmarks = 68;

struct Landmarks {
  std::array<Eigen::Vector2f, kNumLandmarks> p{};
  // The face detector's box (pixels) the shape was fitted in.
  float box_x = 0, box_y = 0, box_w = 0, box_h = 0;
  // dlib's detection score (HOG-SVM margin; > 0 is a detection, ~1+ sure).
  float detector_score = 0;
};

}  // namespace mimic
