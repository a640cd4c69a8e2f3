#include "sender/appearance/appearance_capture.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sender/observe/landmark_detector.h"
#include "sender/observe/observation.h"

namespace mimic {
namespace {

constexpr double kOpenEye = 0.3;
// Margin around the outline's bounding box, px of the frame: the
// texture fades out over its border (appearance.h).
constexpr int kCropMarginPx = 12;
// The forehead's edge above the brows, interocular distances: at the
// brows' ends and added in the middle (a typical hairline, Farkas 1994:
// trichion ~0.9 IOD above the brows; lower, so the hair stays out).
constexpr float kForeheadEdge = 0.35f, kForeheadMiddle = 0.3f;
// The texture fades out over this inside the outline, interocular
// distances: the jaw-line points sit on the face's edge, give or take.
constexpr float kOutlineFadeIod = 0.2f;
constexpr float kJawInsetIod = 0.04f;

TextureProjection FrameProjection(const ShapeFit& fit) {
  TextureProjection p;
  p.roll = static_cast<float>(fit.roll);
  p.yaw = static_cast<float>(fit.yaw);
  p.pitch = static_cast<float>(fit.pitch);
  p.scale_px_per_mm = static_cast<float>(fit.scale_px_per_mm);
  p.offset_px = fit.translation_px.cast<float>();
  return p;
}

}  // namespace

double LandmarkNeutrality(const Landmarks& landmarks) {
  const ObserverSignals s = Measure(landmarks);
  return 2 * std::abs(s.yaw) + 2 * std::abs(s.pitch) + std::abs(s.roll) + 4 * s.mouth_open +
         4 * std::max(0.0, kOpenEye - s.ear_l) + 4 * std::max(0.0, kOpenEye - s.ear_r);
}

StatusOr<Appearance> BuildAppearance(const cv::Mat& bgr, const Landmarks& landmarks,
                                     const ShapeFit& fit, AppearanceSource source,
                                     int64_t source_frame, const AppearanceOptions& options) {
  if (bgr.empty() || bgr.type() != CV_8UC3)
    return InvalidArgument("appearance needs a colour picture");
  // The face's outline, frame px: the jaw line, then the brows raised to
  // about the hairline (higher in the middle), so the forehead is in and
  // the background beside the cheeks and the neck under the chin are out.
  const Eigen::Vector2f eye_line = landmarks.p[45] - landmarks.p[36];
  const float iod = eye_line.norm();
  if (!(iod > 0)) return UnusableInput("appearance: the landmarks have no eye line");
  const Eigen::Vector2f up = Eigen::Vector2f(eye_line.y(), -eye_line.x()) / iod;
  std::vector<Eigen::Vector2f> outline;
  // The jaw line drawn in a little: dlib's points stray onto the
  // background beside the cheeks.
  const Eigen::Vector2f centre = 0.5f * (landmarks.p[27] + landmarks.p[8]);
  for (int k = 0; k <= 16; ++k) {
    const Eigen::Vector2f out = landmarks.p[k] - centre;
    outline.push_back(landmarks.p[k] - kJawInsetIod * iod * out.normalized());
  }
  for (int k = 26; k >= 17; --k) {
    const float t = (k - 21.5f) / 4.5f;  // -1 .. 1 across the brows
    outline.push_back(landmarks.p[k] + (kForeheadEdge + kForeheadMiddle * (1 - t * t)) * iod * up);
  }
  float x0 = std::numeric_limits<float>::max(), y0 = x0, x1 = -x0, y1 = -x0;
  for (const Eigen::Vector2f& u : outline) {
    x0 = std::min(x0, u.x());
    y0 = std::min(y0, u.y());
    x1 = std::max(x1, u.x());
    y1 = std::max(y1, u.y());
  }
  const TextureProjection frame = FrameProjection(fit);
  const cv::Rect want(static_cast<int>(std::floor(x0)) - kCropMarginPx,
                      static_cast<int>(std::floor(y0)) - kCropMarginPx,
                      static_cast<int>(std::ceil(x1 - x0)) + 2 * kCropMarginPx,
                      static_cast<int>(std::ceil(y1 - y0)) + 2 * kCropMarginPx);
  const cv::Rect crop = want & cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (crop.width < kAppearanceMinTextureSide || crop.height < kAppearanceMinTextureSide) {
    return UnusableInput("appearance: the face is too small or out of the picture");
  }
  const double k = std::min(
      1.0, static_cast<double>(options.max_texture_side) / std::max(crop.width, crop.height));
  cv::Mat texture;
  cv::resize(
      bgr(crop), texture,
      cv::Size(std::max(kAppearanceMinTextureSide, static_cast<int>(std::lround(crop.width * k))),
               std::max(kAppearanceMinTextureSide, static_cast<int>(std::lround(crop.height * k)))),
      0, 0, cv::INTER_AREA);
  const double kx = static_cast<double>(texture.cols) / crop.width;
  const double ky = static_cast<double>(texture.rows) / crop.height;

  Appearance a;
  a.conformation = fit.conformation;
  a.source = source;
  a.source_frame = source_frame;
  a.texture_width = texture.cols;
  a.texture_height = texture.rows;
  TextureProjection& p = a.projection;
  p = frame;
  // Frame pixels to texture pixels: shift by the crop, scale (kx ≈ ky).
  const auto to_texture = [&](const Eigen::Vector2d& u) {
    return Eigen::Vector2f(static_cast<float>((u.x() - crop.x) * kx),
                           static_cast<float>((u.y() - crop.y) * ky));
  };
  p.scale_px_per_mm = static_cast<float>(fit.scale_px_per_mm * kx);
  p.offset_px = to_texture(fit.translation_px);
  for (int i = 0; i < kNumModelLandmarks; ++i) {
    // The jaw line beside the chin is on the silhouette, where the model's
    // points are approximate: warping them folded the jaw's sides.
    if (!ShapeFitUses(i) || (i < 6 || (i > 10 && i < 17))) continue;
    const Eigen::Vector2f anchor = to_texture(fit.projected[i]);
    const Eigen::Vector2f offset = to_texture(landmarks.p[i].cast<double>()) - anchor;
    if (!(offset.norm() <= 64.0f)) continue;  // a misread point (appearance.h limit): no warp there
    p.warp_anchor.push_back(anchor);
    p.warp_offset.push_back(offset);
  }
  p.warp_sigma_px = std::max(2.0f, static_cast<float>(0.2 * fit.iod_px * kx));
  for (const Eigen::Vector2f& u : outline) p.outline.push_back(to_texture(u.cast<double>()));
  p.outline_fade_px = std::clamp(static_cast<float>(kOutlineFadeIod * iod * kx), 0.5f, 256.0f);

  std::vector<uint8_t> jpeg;
  for (int q = options.first_quality; q >= options.min_quality; q -= 5) {
    cv::imencode(".jpg", texture, jpeg, {cv::IMWRITE_JPEG_QUALITY, q});
    if (jpeg.size() <= options.max_jpeg_bytes) break;
  }
  if (jpeg.size() > options.max_jpeg_bytes) {
    return UnusableInput("appearance: the face crop does not fit in " +
                         std::to_string(options.max_jpeg_bytes) + " bytes");
  }
  a.jpeg = std::move(jpeg);
  MIMIC_RETURN_IF_ERROR(ValidateAppearance(a));
  return a;
}

StatusOr<Appearance> AppearanceFromPicture(const std::string& path, LandmarkDetector& detector,
                                           const AppearanceOptions& options) {
  const cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
  if (bgr.empty()) return NotFound("appearance picture " + path + " does not load");
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  detector.Reset();
  const std::optional<Landmarks> landmarks = detector.Detect(grey);
  if (!landmarks) return UnusableInput("appearance picture " + path + ": no face found in it");
  const ShapeFit fit = FitShape(*landmarks, 0, 0, 0);
  return BuildAppearance(bgr, *landmarks, fit, AppearanceSource::kPicture, -1, options);
}

void AppearanceCapture::Offer(int kept_index, int64_t source_frame, const cv::Mat& bgr,
                              const Landmarks& landmarks) {
  if (bgr.empty() || bgr.type() != CV_8UC3) return;
  const double n = LandmarkNeutrality(landmarks);
  if (static_cast<int>(candidates_.size()) >= options_.max_candidates) {
    auto worst = std::max_element(
        candidates_.begin(), candidates_.end(),
        [](const Candidate& a, const Candidate& b) { return a.neutrality < b.neutrality; });
    if (worst->neutrality <= n) return;
    candidates_.erase(worst);
  }
  candidates_.push_back({kept_index, source_frame, n, bgr.clone(), landmarks});
}

StatusOr<Appearance> AppearanceCapture::Finish(const std::vector<TeacherFit>& fits,
                                               double usual_yaw, double usual_pitch) const {
  const Candidate* best = nullptr;
  double best_score = std::numeric_limits<double>::max();
  const TeacherFit* best_fit = nullptr;
  for (const Candidate& c : candidates_) {
    if (c.kept_index < 0 || c.kept_index >= static_cast<int>(fits.size())) continue;
    const TeacherFit& f = fits[c.kept_index];
    if (!f.trusted) continue;
    double score = c.neutrality + std::abs(f.y[kHeadYaw] + usual_yaw) +
                   std::abs(f.y[kHeadPitch] + usual_pitch);
    for (int j = 0; j < kNumMuscles; ++j) score += f.y[j];
    if (score < best_score) {
      best_score = score;
      best = &c;
      best_fit = &f;
    }
  }
  if (best == nullptr) return UnusableInput("appearance: no neutral frame the teacher trusted");
  const ShapeFit shape =
      FitShape(best->landmarks, best_fit->y[kHeadRoll], best_fit->y[kHeadYaw] + usual_yaw,
               best_fit->y[kHeadPitch] + usual_pitch);
  return BuildAppearance(best->bgr, best->landmarks, shape, AppearanceSource::kCamera,
                         best->source_frame, options_);
}

}  // namespace mimic
