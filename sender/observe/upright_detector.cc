#include "sender/observe/upright_detector.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "sender/observe/observation.h"

namespace mimic {
namespace {

// Re-fits of one frame at a new turn, at most.
constexpr int kMaxTurns = 3;
// The turned window: this many of the face's box sides across (the
// detector's tracking crop is 2), at most 2x the frame's pixels and no
// wider than the detector's quick whole-frame search (landmark_detector.cc,
// kQuickSearchWidth: a wider image is first scanned reduced to 640 px, and
// that coarser box moved the test portrait's fitted roll by 0.04 rad).
constexpr float kWindowFaces = 3.0f;
constexpr double kMaxTurnScale = 2.0;
constexpr double kMaxWindowPx = 640.0;
// The window is re-centred when the face's centre has left the window's by
// more than this fraction of the box's side, or its side has changed by
// more than kWindowResize.
constexpr float kWindowHold = 0.4f;
constexpr float kWindowResize = 1.25f;
// Within a frame being re-fitted, the turn follows the fitted roll to this
// (radians).
constexpr float kRollSettle = 0.02f;

// The affine map of frame pixels onto the turned window: rotated
// counter-clockwise by `turn` (undoing a clockwise roll) and scaled by
// `scale` about `centre`, which lands in the middle of a `side` x `side`
// window.
cv::Mat WindowMap(const Eigen::Vector2f& centre, float turn, double scale, int side) {
  cv::Mat m =
      cv::getRotationMatrix2D(cv::Point2f(centre.x(), centre.y()), turn * 180.0 / CV_PI, scale);
  m.at<double>(0, 2) += side / 2.0 - centre.x();
  m.at<double>(1, 2) += side / 2.0 - centre.y();
  return m;
}

Eigen::Vector2f BoxCentre(const Landmarks& l) {
  return Eigen::Vector2f(l.box_x + l.box_w / 2, l.box_y + l.box_h / 2);
}

Eigen::Vector2f Apply(const cv::Mat& m, const Eigen::Vector2f& p) {
  return Eigen::Vector2f(static_cast<float>(m.at<double>(0, 0) * p.x() +
                                            m.at<double>(0, 1) * p.y() + m.at<double>(0, 2)),
                         static_cast<float>(m.at<double>(1, 0) * p.x() +
                                            m.at<double>(1, 1) * p.y() + m.at<double>(1, 2)));
}

}  // namespace

UprightDetector::UprightDetector(std::unique_ptr<LandmarkDetector> detector)
    : detector_(std::move(detector)) {}

void UprightDetector::Reset() {
  detector_->Reset();
  turn_ = 0;
}

void UprightDetector::SetTurn(float turn, const Landmarks& face) {
  turn_ = turn;
  HoldWindowOn(face);
}

void UprightDetector::HoldWindowOn(const Landmarks& face) {
  window_centre_ = BoxCentre(face);
  window_face_ = std::max(face.box_w, face.box_h);
  // The detector's tracking box is in the old window's pixels.
  detector_->Reset();
}

std::optional<Landmarks> UprightDetector::Detect(const cv::Mat& grey) {
  std::optional<Landmarks> face = DetectTurned(grey);
  if (!face && turn_ != 0) {
    turn_ = 0;
    detector_->Reset();
    face = DetectTurned(grey);
  }
  if (!face) return std::nullopt;
  // A face fitted far from upright reads its roll less exactly: a few fits,
  // each nearer upright, settle the turn.
  float tolerance = kRollHold;
  for (int pass = 0; pass < kMaxTurns; ++pass) {
    const float roll = Measure(*face).roll;
    if (!std::isfinite(roll) || std::abs(roll - turn_) <= tolerance) break;
    const float turn = std::abs(roll) <= kUprightRoll ? 0.0f : roll;
    if (turn == turn_) break;
    SetTurn(turn, *face);
    std::optional<Landmarks> again = DetectTurned(grey);
    if (!again) break;
    face = std::move(again);
    // Once turning, settle on the face's own roll.
    tolerance = kRollSettle;
  }
  if (turn_ != 0) {
    const float side = std::max(face->box_w, face->box_h);
    const bool moved = (BoxCentre(*face) - window_centre_).norm() > kWindowHold * window_face_;
    const bool resized = side > kWindowResize * window_face_ || side * kWindowResize < window_face_;
    if (moved || resized) HoldWindowOn(*face);  // for the next frame
  }
  return face;
}

std::optional<Landmarks> UprightDetector::DetectTurned(const cv::Mat& grey) {
  if (turn_ == 0 || grey.empty()) return detector_->Detect(grey);
  const double across = kWindowFaces * window_face_;
  const double scale = std::clamp(kMaxWindowPx / across, 1.0, kMaxTurnScale);
  const int side = static_cast<int>(std::ceil(across * scale));
  const cv::Mat to_turned = WindowMap(window_centre_, turn_, scale, side);
  // Replicated edges, so a window past the frame's edge adds no strong
  // edges of its own.
  cv::warpAffine(grey, turned_, to_turned, cv::Size(side, side), cv::INTER_CUBIC,
                 cv::BORDER_REPLICATE);
  std::optional<Landmarks> face = detector_->Detect(turned_);
  if (!face) return std::nullopt;
  cv::Mat back;
  cv::invertAffineTransform(to_turned, back);
  for (Eigen::Vector2f& p : face->p) p = Apply(back, p);
  const Eigen::Vector2f centre = Apply(back, BoxCentre(*face));
  face->box_w /= static_cast<float>(scale);
  face->box_h /= static_cast<float>(scale);
  face->box_x = centre.x() - face->box_w / 2;
  face->box_y = centre.y() - face->box_h / 2;
  return face;
}

}  // namespace mimic
