// AppearanceCapture: the person's own face (common/appearance/
// appearance.h) from a label-free calibration. While the calibration
// records, every kept frame with landmarks is offered with its colour; the
// capture keeps the colour of the few frames that look most neutral by
// their landmarks alone (frontal, eyes open, mouth closed). At the end,
// with the landmark teacher's fits of those frames, it picks the one whose
// fitted expression is closest to rest, fits the head's shape and pose to
// its landmarks (shape_fit.h), cuts the face out and encodes it as JPEG,
// quality stepped down until it fits kAppearanceMaxJpegBytes.
//
// Neutrality, lower is more neutral (landmarks in units of the
// interocular distance, angles in radians, activations in [0, 1]):
//   by landmarks:  2 |yaw| + 2 |pitch| + |roll| + 4 mouth_open
//                  + 4 max(0, 0.3 − ear) for each eye     (observation.h)
//   with the fit:  that + Σ_j a_j over the face controls
//                  + |yaw| + |pitch| of the fitted head, usual pose added back
//
// Units: pixels of the frames offered; memory: at most max_candidates
// colour frames.
// Thread-safety: not thread-safe; one owner.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "common/appearance/appearance.h"
#include "common/base/status.h"
#include "sender/appearance/shape_fit.h"
#include "sender/calib/landmark_teacher.h"
#include "sender/observe/landmarks.h"

namespace mimic {

struct AppearanceOptions {
  int max_candidates = 8;
  int max_texture_side = 256;  // the crop is scaled down to this, never up
  size_t max_jpeg_bytes = kAppearanceMaxJpegBytes;
  int first_quality = 90, min_quality = 30;  // JPEG quality steps of 5
};

// The by-landmarks part of the neutrality above.
double LandmarkNeutrality(const Landmarks& landmarks);

// The appearance of `bgr` (CV_8UC3) whose face `fit` fitted (FitShape of
// `landmarks`, in its pixels). kUnusableInput when the face does not fit in
// the picture or no JPEG quality down to min_quality fits the byte limit.
StatusOr<Appearance> BuildAppearance(const cv::Mat& bgr, const Landmarks& landmarks,
                                     const ShapeFit& fit, AppearanceSource source,
                                     int64_t source_frame, const AppearanceOptions& options = {});

class LandmarkDetector;  // sender/observe/landmark_detector.h

// The appearance of a chosen picture (mimic-send --appearance FILE: a
// photo or an avatar texture with a face dlib finds): its landmarks by
// `detector`, fitted from a frontal start. kNotFound / kUnusableInput
// when the file does not load or shows no face.
StatusOr<Appearance> AppearanceFromPicture(const std::string& path, LandmarkDetector& detector,
                                           const AppearanceOptions& options = {});

class AppearanceCapture {
 public:
  explicit AppearanceCapture(const AppearanceOptions& options = {}) : options_(options) {}

  // Kept calibration frame number `kept_index` (its index among the kept
  // frames, as the teacher's fits are numbered), input frame
  // `source_frame`, with its colour and landmarks.
  void Offer(int kept_index, int64_t source_frame, const cv::Mat& bgr, const Landmarks& landmarks);

  // The appearance of the most neutral candidate, by the teacher's fits
  // (`fits[kept_index]`; its usual yaw and pitch); kUnusableInput when no
  // candidate has a trusted fit.
  StatusOr<Appearance> Finish(const std::vector<TeacherFit>& fits, double usual_yaw,
                              double usual_pitch) const;

  size_t candidates() const { return candidates_.size(); }

 private:
  struct Candidate {
    int kept_index = 0;
    int64_t source_frame = 0;
    double neutrality = 0;
    cv::Mat bgr;
    Landmarks landmarks;
  };
  AppearanceOptions options_;
  std::vector<Candidate> candidates_;
};

}  // namespace mimic
