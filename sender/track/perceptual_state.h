// PerceptualState: the plain value the tracker hands to the mapper once per
// frame (paper §3): for each face region the ensemble X of view correlation
// scores at the selected unit, plus where the face is and how sure we are.
//
// Units and conventions
//   - time: capture time of the frame, microseconds (mimic::Micros).
//   - x[r](i): zero-mean normalized correlation of view i of region r with
//     the image at the transformation of the region's winning unit, in
//     [-1, 1] (1 = identical up to gain/offset). Its length is the number of
//     views the region has (it grows during view clustering; 0 when the
//     region has no views yet). When face_found is false the scores are
//     those of the last search and should not drive the face.
//   - face: the full-face network's winning transformation. tx, ty are the
//     centre of the face window in image pixels (x right, y down; OpenCV's
//     convention: the top-left pixel's centre is (0, 0)); scale is the window size relative to
//     the initial (calibrated) view; roll is radians, +ve = clockwise in
//     the image (the same sign as the motor vector's head roll).
//   - regions[r]: the same for each region's own winning unit.
//   - confidence: in [0, 1]; the best full-face score, clamped at 0; 0
//     while the face window reaches outside the image (tracker.h: what is
//     matched then is part of a face leaving the picture).
//
// No OpenCV here on purpose: the mapper, calibration and tests use this
// value without linking vision code.
//
// Thread-safety: a value; copy it to hand it to another thread.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "common/base/clock.h"

namespace mimic {

// The independent perceptual regions of paper §6 / Figure 3(a), plus the
// full face. "Left"/"right" are the subject's own sides, as in the motor set:
// the subject's left eye appears on the right of an unmirrored image.
enum class FaceRegion : uint8_t {
  kFace = 0,
  kLeftEye,
  kRightEye,
  kLeftBrow,
  kRightBrow,
  kMouth,
};
inline constexpr int kNumFaceRegions = 6;

inline const char* FaceRegionName(FaceRegion r) {
  switch (r) {
    case FaceRegion::kFace:
      return "face";
    case FaceRegion::kLeftEye:
      return "left_eye";
    case FaceRegion::kRightEye:
      return "right_eye";
    case FaceRegion::kLeftBrow:
      return "left_brow";
    case FaceRegion::kRightBrow:
      return "right_brow";
    case FaceRegion::kMouth:
      return "mouth";
  }
  return "?";
}

// A similarity transformation of a region window: centre (pixels), size
// relative to the initial view, in-plane rotation (radians, clockwise +ve).
struct RegionTransform {
  float tx = 0.0f;
  float ty = 0.0f;
  float scale = 1.0f;
  float roll = 0.0f;
};

struct RegionState {
  RegionTransform transform;
  int best_view = -1;       // index into x of the maximal unit's view, -1 if none
  float best_score = 0.0f;  // x(best_view), or 0 without views
};

struct PerceptualState {
  Micros time = 0;
  int64_t frame_index = 0;
  int image_width = 0;  // pixels, of the analysed frame
  int image_height = 0;
  std::array<Eigen::VectorXf, kNumFaceRegions> x;  // view scores per region
  std::array<RegionState, kNumFaceRegions> regions;
  RegionTransform face;     // == regions[kFace].transform
  float confidence = 0.0f;  // [0, 1]
  bool face_found = false;

  const Eigen::VectorXf& X(FaceRegion r) const { return x[static_cast<int>(r)]; }
  const RegionState& StateOf(FaceRegion r) const { return regions[static_cast<int>(r)]; }
};

}  // namespace mimic
