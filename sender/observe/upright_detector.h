// UprightDetector: the landmark observer (LandmarkDetector) with a rolled
// head turned upright before the shape is fitted, and the points turned back.
//
// dlib's shape predictor starts from an upright mean shape in the detector's
// box. On the receiver's rendered face rolled 0.21 rad (cap12_rolled) the
// eyes' aspect it read followed the streamed lids at r 0.46-0.48 (0.63
// with each frame searched alone), where the upright clip's far face reads
// 0.72-0.75; the same video turned back by ffmpeg read 0.68 and the
// end-to-end eye measure went 0.50 -> 0.73. Turned back part of the way, a
// residual roll of 0.16 rad read e2e 0.61, 0.11 rad and less 0.72-0.73: the
// loss starts above about 0.1 rad (docs/observer.md, "A rolled head").
//
// Policy: the frame is turned by `turn` (radians, the roll it undoes),
// which starts at 0 and is set to the face's measured roll (the eye line
// p36 -> p45 in the frame's pixels) when that roll has left it by more than
// kRollHold, or to 0 when the roll is within kUprightRoll of upright. The
// frame is then fitted again at the new turn, and again (three fits at
// most) while the refitted roll differs from the turn by more than 0.02
// rad: a face fitted far from upright reads its roll less exactly.
// A face that stays within kUprightRoll is never turned (its readings are
// the plain detector's); a rolled one is turned by the same angle frame
// after frame, so the detector's tracking crop holds as it does upright
// (cap12_rolled, its head at 0.12-0.33 rad: the turn changed 5 times in
// the input's 750 frames, 6 in the far face's 763).
// A turned frame with no face is searched again unturned.
//
// What is fitted is a square window around the face, three of its
// detector boxes across, rotated about the face's centre, bicubic and
// upsampled (2x, less where the window would pass 640 px, the width above
// which the detector's whole-image search scans a reduced copy first). The
// window is held while the face's centre stays within 0.4 of a box side of
// where it was put and its size within a factor 1.25, so the detector's
// tracking crop holds inside it. Why upsample: the predictor's points are
// whole pixels of the image it fits, and on small eyes that rounding and
// resampling blur move the eye aspect a lot (the test portrait shifted half
// a pixel bilinearly read 0.27 / 0.28 for 0.36 / 0.34); the rolled clip's
// eyes agreed with the upright clip's at r 0.78 unturned, 0.70 turned at
// its own size, 0.81 turned at 2x. Points come back in the given frame's
// pixels (no longer whole pixels); the box is the detector's box, scaled
// back, axis-aligned, around its turned-back centre.
//
// Units: radians, +ve clockwise in the image (observation.h's roll);
// pixels of the frame given.
//
// Thread-safety: not thread-safe (it keeps the detector's state and the
// turn); one per thread.
#pragma once

#include <memory>
#include <optional>

#include <opencv2/core.hpp>

#include "sender/observe/landmark_detector.h"
#include "sender/observe/landmarks.h"

namespace mimic {

class UprightDetector {
 public:
  // A face rolled less than this is not turned (radians; the rendered
  // face's eyes read as upright with 0.11 rad of roll left and lost them
  // with 0.16; turning a face the plain detector reads well costs a little,
  // so a head near upright is left alone).
  static constexpr float kUprightRoll = 0.15f;
  // A change of roll smaller than this keeps the turn (radians; the
  // readings held with 0.11 rad of roll left).
  static constexpr float kRollHold = 0.1f;

  explicit UprightDetector(std::unique_ptr<LandmarkDetector> detector);

  // As LandmarkDetector::Detect, in `grey`'s pixels.
  std::optional<Landmarks> Detect(const cv::Mat& grey);

  // Forgets the face and the turn.
  void Reset();

  // The roll the last frame was turned by (radians).
  float turn() const { return turn_; }

 private:
  std::optional<Landmarks> DetectTurned(const cv::Mat& grey);
  void SetTurn(float turn, const Landmarks& face);
  void HoldWindowOn(const Landmarks& face);

  std::unique_ptr<LandmarkDetector> detector_;
  float turn_ = 0;
  // The turned window: the face's box centre and side (frame pixels) it is
  // held on.
  Eigen::Vector2f window_centre_ = Eigen::Vector2f::Zero();
  float window_face_ = 0;
  cv::Mat turned_;
};

}  // namespace mimic
