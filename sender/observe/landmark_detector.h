// LandmarkDetector: finds one face in a grey frame and fits dlib's 68-point
// shape to it (landmarks.h). It is the project's independent observer: it
// shares nothing with the tracker (no views, no Haar cascades), so its
// readings can judge the tracker and the rendered far face from outside.
//
// Search policy, for speed on video:
//   - no face in the previous frame (or after Reset()): the whole frame is
//     searched; a frame wider than 640 px first as a copy reduced to 640 px
//     wide (a 1280×720 frame: 4× fewer pixels scanned; faces from ~120 px
//     are found there), and, when that finds none, at the scale min_face_px
//     needs: native, or upsampled when min_face_px is under what the HOG
//     detector finds at native scale (boxes of ~60 px; capped at 1280×960
//     pixels scanned);
//   - a face in the previous frame: only a square crop around its box
//     (crop_factor × the box side) is searched, rescaled so the face is
//     about track_face_px wide (small faces upsampled, large ones reduced;
//     the scan then costs the same whatever the face's size); when the crop
//     finds nothing the whole frame is searched in the same call.
// The shape predictor always runs on the original frame, so the points are
// in its pixels.
//
// The crop stays put while the face does: it is centred on an anchor box
// that moves to the detector's box only when that box has left it by more
// than crop_hold of its side. Re-centred on every frame's box, the crop's
// own position and scale fed back into the detector's stepped boxes (8-px
// HOG cells, scales a sixth apart; the predictor follows its box): a face
// held perfectly still read boxes jumping ~8 % of their side every frame
// and an eye aspect trembling ±0.016. Held, the same frame is the same
// search, so a still face reads still, and a moving one is boxed as a
// whole-frame search would box it.
//
// Following (redetect_every > 1, the sender's observed face): the HOG scan
// costs more than twice the shape predictor, so between scans the predictor runs in a box carried by
// the points themselves — the box the last scan's points implied, moved
// when this frame's points put it more than kFollowHold of its side away —
// and the detector scans again every redetect_every frames, or sooner when
// the points' size leaves the last scan's by more than kFollowSpread (a
// face gone, a hand in front). A scan whose box is within crop_hold of the
// held one only confirms the face: the held box stays, so a still face
// keeps one box (scans step a sixth in size) and reads still.
//
// Units: pixels of the frame given; detector scores are dlib's HOG-SVM
// margins (> threshold is a detection).
//
// Thread-safety: not thread-safe (it keeps the previous box and dlib's
// scratch); one detector per thread. dlib stays inside the .cc file.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "common/base/status.h"
#include "sender/observe/landmarks.h"

namespace mimic {

inline constexpr char kDefaultLandmarkModel[] =
    "/usr/share/dlib/shape_predictor_68_face_landmarks.dat";

struct LandmarkDetectorOptions {
  std::string model_path = kDefaultLandmarkModel;
  // The smallest face (detector box width, pixels; the box spans about the
  // eyebrows to the chin) a full-frame search must find.
  int min_face_px = 60;
  // Face width the crop is rescaled to when re-detecting near the last box.
  int track_face_px = 120;
  // Side of the re-detection crop over the previous box's side.
  float crop_factor = 2.0f;
  // dlib's adjust_threshold: detections scoring above it count.
  float detect_threshold = 0.0f;
  // Re-detect near the previous box (false: every frame is a full search,
  // read alone).
  bool track = true;
  // Tracking: the crop is re-centred when the face's box has moved (centre
  // or side) more than this fraction of the anchor's side. 0: every frame.
  float crop_hold = 0.15f;
  // Following: frames from one HOG scan to the next (1: every frame is
  // scanned). Needs track.
  int redetect_every = 1;
};

class LandmarkDetector {
 public:
  // Following: how far (fraction of the box's side) the points may move the
  // box before it moves with them, and how far their size may leave the
  // last scan's (ratio) before the detector looks again.
  static constexpr float kFollowHold = 0.05f;
  static constexpr float kFollowSpread = 1.2f;

  // Loads the shape predictor (~100 MB, ~2 s; detectors alive at once share
  // one copy per model file). kNotFound if model_path does not exist,
  // kCorrupt if it does not deserialize, kInvalidArgument for out-of-range
  // options; both name the path.
  static StatusOr<std::unique_ptr<LandmarkDetector>> Create(
      const LandmarkDetectorOptions& options = {});
  ~LandmarkDetector();
  LandmarkDetector(const LandmarkDetector&) = delete;
  LandmarkDetector& operator=(const LandmarkDetector&) = delete;

  // The best-scoring face of `grey` (CV_8UC1; any other type or an empty
  // image finds nothing) and its 68 points, or nullopt.
  std::optional<Landmarks> Detect(const cv::Mat& grey);

  // Forgets the previous box: the next Detect searches the whole frame
  // (call between unrelated images or videos).
  void Reset();

  // How many Detect calls fell back to (or started with) a full-frame
  // search; for tests and progress reports.
  int64_t full_searches() const { return full_searches_; }
  // How many Detect calls ran the HOG detector at all (crop or frame).
  int64_t scans() const { return scans_; }

  const LandmarkDetectorOptions& options() const { return options_; }

 private:
  struct Impl;
  LandmarkDetector(LandmarkDetectorOptions options, std::unique_ptr<Impl> impl);

  LandmarkDetectorOptions options_;
  std::unique_ptr<Impl> impl_;
  int64_t full_searches_ = 0;
  int64_t scans_ = 0;
};

}  // namespace mimic
