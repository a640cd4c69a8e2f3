#include "sender/capture/still_actor_source.h"

#include <cmath>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

namespace mimic {
namespace {

// Scene grey range: a well-exposed face, so gain 0.7–1.3 and offset ±30
// stay inside [0, 255].
constexpr float kSceneLow = 40.0f;
constexpr float kSceneHigh = 190.0f;

// A displacement bump in face-normalised coordinates (face window width =
// 1, origin at the window centre, y down): content near `centre` moves by
// `shift` with a Gaussian fall-off of width `sigma`.
struct Bump {
  float cx, cy, sigma, dx, dy;
};

float Gauss(float x, float y, const Bump& b) {
  const float ex = x - b.cx, ey = y - b.cy;
  return std::exp(-(ex * ex + ey * ey) / (2.0f * b.sigma * b.sigma));
}

std::vector<Bump> ExpressionBumps(float smile, float surprise) {
  std::vector<Bump> bumps;
  for (float side : {-1.0f, 1.0f}) {
    if (smile > 0.0f) {
      // Mouth corners up and out, cheeks raised, lower lids pushed up.
      bumps.push_back({side * 0.15f, 0.28f, 0.09f, side * 0.09f * smile, -0.08f * smile});
      bumps.push_back({side * 0.21f, 0.12f, 0.11f, 0.0f, -0.06f * smile});
      bumps.push_back({side * 0.20f, -0.05f, 0.05f, 0.0f, -0.03f * smile});
    }
    if (surprise > 0.0f) {
      // Brows high, upper lids open.
      bumps.push_back({side * 0.19f, -0.23f, 0.12f, 0.0f, -0.12f * surprise});
      bumps.push_back({side * 0.20f, -0.14f, 0.05f, 0.0f, -0.03f * surprise});
    }
  }
  // Jaw drop.
  if (surprise > 0.0f) bumps.push_back({0.0f, 0.50f, 0.20f, 0.0f, 0.16f * surprise});
  return bumps;
}

}  // namespace

StillActorSource::StillActorSource(StillActorOptions options, cv::Mat scene, SourceInfo info)
    : options_(std::move(options)),
      scene_(std::move(scene)),
      info_(std::move(info)),
      rng_(options_.seed) {}

StatusOr<std::unique_ptr<StillActorSource>> StillActorSource::Open(StillActorOptions options) {
  if (!options.script) return InvalidArgument("still actor: no script");
  if (options.width < 16 || options.height < 16 || options.face_width_px < 8.0f ||
      !(options.fps > 0.0) || options.frame_count < 0) {
    return InvalidArgument("still actor: output size, face width, fps or frame count out of range");
  }
  cv::Mat grey = cv::imread(options.image_path, cv::IMREAD_GRAYSCALE);
  if (grey.empty()) return NotFound("still actor: cannot read image " + options.image_path);
  if (options.face_in_still.empty()) {
    cv::CascadeClassifier cascade;
    if (!cascade.load(options.cascade_path)) {
      return NotFound("still actor: cannot load cascade " + options.cascade_path);
    }
    std::vector<cv::Rect> faces;
    cascade.detectMultiScale(grey, faces, 1.1, 5, 0, cv::Size(40, 40));
    if (faces.empty()) return NotFound("still actor: no face found in " + options.image_path);
    options.face_in_still =
        *std::max_element(faces.begin(), faces.end(),
                          [](const cv::Rect& a, const cv::Rect& b) { return a.area() < b.area(); });
  }
  cv::Mat scene;
  grey.convertTo(scene, CV_32F, (kSceneHigh - kSceneLow) / 255.0, kSceneLow);
  SourceInfo info;
  info.description = "still actor " + options.image_path;
  info.width = options.width;
  info.height = options.height;
  info.fps = options.fps;
  info.frame_count = options.frame_count;
  return std::unique_ptr<StillActorSource>(
      new StillActorSource(std::move(options), std::move(scene), std::move(info)));
}

Frame StillActorSource::Render(const ActorState& s, int64_t index) {
  const cv::Rect& r = options_.face_in_still;
  const float fw = static_cast<float>(r.width);
  const float cx = r.x + 0.5f * (r.width - 1), cy = r.y + 0.5f * (r.height - 1);
  const float k = options_.face_width_px * s.pose.scale / fw;  // output px per still px
  const float c = std::cos(s.pose.roll), sn = std::sin(s.pose.roll);
  const std::vector<Bump> bumps = ExpressionBumps(s.smile, s.surprise);

  cv::Mat map_x(options_.height, options_.width, CV_32F),
      map_y(options_.height, options_.width, CV_32F);
  for (int y = 0; y < options_.height; ++y) {
    float* mx = map_x.ptr<float>(y);
    float* my = map_y.ptr<float>(y);
    for (int x = 0; x < options_.width; ++x) {
      // Output q = t + k R(roll) (p - c)  =>  p = c + R(-roll) (q - t) / k.
      const float qx = x - s.pose.tx, qy = y - s.pose.ty;
      float px = (c * qx + sn * qy) / k, py = (-sn * qx + c * qy) / k;
      float ux = px / fw, uy = py / fw;
      float dx = 0.0f, dy = 0.0f;
      for (const Bump& b : bumps) {
        const float g = Gauss(ux, uy, b);
        dx += g * b.dx;
        dy += g * b.dy;
      }
      mx[x] = cx + (ux - dx) * fw;
      my[x] = cy + (uy - dy) * fw;
    }
  }
  cv::Mat scene;
  cv::remap(scene_, scene, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REFLECT);

  // Appearance changes no warp can make: teeth in a smile, the dark open
  // mouth of a surprise. Drawn in face coordinates, so they follow the pose.
  auto to_out = [&](float ux, float uy) {
    const float px = ux * fw * k, py = uy * fw * k;
    return cv::Point2f(s.pose.tx + c * px - sn * py, s.pose.ty + sn * px + c * py);
  };
  const float deg = s.pose.roll * 180.0f / static_cast<float>(M_PI);
  if (s.smile > 0.05f) {
    cv::Mat teeth(scene.size(), CV_32F, cv::Scalar(0));
    cv::ellipse(teeth,
                cv::RotatedRect(to_out(0.0f, 0.25f),
                                cv::Size2f(0.26f * fw * k, 0.07f * fw * k * s.smile), deg),
                cv::Scalar(1.0), -1, cv::LINE_AA);
    cv::GaussianBlur(teeth, teeth, cv::Size(5, 5), 1.2);
    scene = scene + teeth.mul(cv::Scalar(185.0f) - scene);
  }
  if (s.surprise > 0.05f) {
    cv::Mat hole(scene.size(), CV_32F, cv::Scalar(0));
    cv::ellipse(hole,
                cv::RotatedRect(to_out(0.0f, 0.33f),
                                cv::Size2f(0.15f * fw * k, 0.22f * fw * k * s.surprise), deg),
                cv::Scalar(1.0), -1, cv::LINE_AA);
    cv::GaussianBlur(hole, hole, cv::Size(5, 5), 1.2);
    scene = scene + hole.mul(cv::Scalar(kSceneLow + 5.0f) - scene);
  }

  cv::Mat lit = scene * s.gain + s.offset;
  if (s.noise_sigma > 0.0f) {
    cv::Mat noise(lit.size(), CV_32F);
    rng_.fill(noise, cv::RNG::NORMAL, 0.0, s.noise_sigma);
    lit += noise;
  }
  Frame f;
  lit.convertTo(f.grey, CV_8U);  // saturating round
  f.index = index;
  f.capture_time =
      static_cast<Micros>(std::llround(static_cast<double>(index) * 1e6 / options_.fps));
  GroundTruth t;
  t.pose = s.pose;
  t.gain = s.gain;
  t.offset = s.offset;
  t.noise_sigma = s.noise_sigma;
  t.y[kZygomaticMajorL] = t.y[kZygomaticMajorR] = s.smile;
  t.y[kFrontalisInnerL] = t.y[kFrontalisInnerR] = s.surprise;
  t.y[kHeadTx] = (s.pose.tx - 0.5f * (options_.width - 1)) / options_.width;
  t.y[kHeadTy] = (s.pose.ty - 0.5f * (options_.height - 1)) / options_.height;
  t.y[kHeadScale] = s.pose.scale;
  t.y[kHeadRoll] = s.pose.roll;
  f.truth = t;
  return f;
}

StatusOr<Frame> StillActorSource::Next() {
  if (AtEnd()) return EndOfStream();
  const int64_t i = next_++;
  return Render(options_.script(i), i);
}

}  // namespace mimic
