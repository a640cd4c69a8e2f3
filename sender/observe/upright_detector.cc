#include "sender/observe/upright_detector.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "sender/observe/observation.h"

namespace mimic {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Re-fits of one frame at a new turn, at most.
constexpr int kMaxTurns = 3;
// The turned frame's upsampling (the header says why) and its budget of
// pixels, the detector's own search cap (a 720p frame is turned at 1.15x).
constexpr double kMaxTurnScale = 2.0;
constexpr double kMaxTurnedPixels = 1280.0 * 960.0;
// Within a frame being re-fitted, the turn follows the fitted roll to this
// (radians).
constexpr float kRollSettle = 0.02f;

// The affine map of `size`'s pixels onto a canvas where they are rotated
// counter-clockwise by `turn` (undoing a clockwise roll) about the frame's
// centre and scaled by `scale`; the canvas holds the whole rotated frame.
cv::Mat TurnMap(cv::Size size, float turn, double scale, cv::Size* canvas) {
  const double c = std::abs(std::cos(turn)), s = std::abs(std::sin(turn));
  *canvas = cv::Size(static_cast<int>(std::ceil(scale * (size.width * c + size.height * s))),
                     static_cast<int>(std::ceil(scale * (size.width * s + size.height * c))));
  const cv::Point2f centre(size.width / 2.0f, size.height / 2.0f);
  cv::Mat m = cv::getRotationMatrix2D(centre, turn * 180.0 / kPi, scale);
  m.at<double>(0, 2) += canvas->width / 2.0 - centre.x;
  m.at<double>(1, 2) += canvas->height / 2.0 - centre.y;
  return m;
}

// The scale of the turned frame: kMaxTurnScale, less where that would
// exceed kMaxTurnedPixels, never under 1.
double TurnScale(cv::Size size) {
  const double pixels = static_cast<double>(size.width) * size.height;
  return std::clamp(std::sqrt(kMaxTurnedPixels / pixels), 1.0, kMaxTurnScale);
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

void UprightDetector::SetTurn(float turn) {
  turn_ = turn;
  // The detector's tracking box is in the old turned frame's pixels.
  detector_->Reset();
}

std::optional<Landmarks> UprightDetector::Detect(const cv::Mat& grey) {
  std::optional<Landmarks> face = DetectTurned(grey);
  if (!face && turn_ != 0) {
    SetTurn(0);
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
    SetTurn(turn);
    std::optional<Landmarks> again = DetectTurned(grey);
    if (!again) break;
    face = std::move(again);
    // Once turning, settle on the face's own roll.
    tolerance = kRollSettle;
  }
  return face;
}

std::optional<Landmarks> UprightDetector::DetectTurned(const cv::Mat& grey) {
  if (turn_ == 0 || grey.empty()) return detector_->Detect(grey);
  cv::Size canvas;
  const double scale = TurnScale(grey.size());
  const cv::Mat to_turned = TurnMap(grey.size(), turn_, scale, &canvas);
  // Replicated edges, so the canvas's corners add no strong edges of their own.
  cv::warpAffine(grey, turned_, to_turned, canvas, cv::INTER_CUBIC, cv::BORDER_REPLICATE);
  std::optional<Landmarks> face = detector_->Detect(turned_);
  if (!face) return std::nullopt;
  cv::Mat back;
  cv::invertAffineTransform(to_turned, back);
  for (Eigen::Vector2f& p : face->p) p = Apply(back, p);
  const Eigen::Vector2f centre =
      Apply(back, Eigen::Vector2f(face->box_x + face->box_w / 2, face->box_y + face->box_h / 2));
  face->box_w /= static_cast<float>(scale);
  face->box_h /= static_cast<float>(scale);
  face->box_x = centre.x() - face->box_w / 2;
  face->box_y = centre.y() - face->box_h / 2;
  return face;
}

}  // namespace mimic
