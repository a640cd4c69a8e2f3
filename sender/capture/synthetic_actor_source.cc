#include "sender/capture/synthetic_actor_source.h"

#include <cmath>
#include <random>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "common/face/expressions.h"
#include "common/face/face_model.h"
#include "common/render/face_renderer.h"

namespace mimic {
namespace {

constexpr float kSceneLow = 40.0f;
constexpr float kSceneHigh = 190.0f;

}  // namespace

std::function<ActorFrame(int64_t)> RandomActorScript(uint64_t seed, double fps) {
  // Sums of a few sinusoids with random phases and periods of 2-8 s: smooth,
  // bounded, never repeating within a test clip.
  struct Wave {
    float amplitude, omega, phase;
  };
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  auto make = [&](int n) {
    std::vector<Wave> waves;
    for (int i = 0; i < n; ++i) {
      const float period_s = 2.0f + 6.0f * unit(rng);
      waves.push_back({1.0f / n, 2.0f * static_cast<float>(M_PI) / period_s,
                       2.0f * static_cast<float>(M_PI) * unit(rng)});
    }
    return waves;
  };
  const auto& presets = Expressions();
  std::vector<std::vector<Wave>> weights;
  for (size_t i = 0; i < presets.size(); ++i) weights.push_back(make(3));
  std::vector<std::vector<Wave>> pose;
  for (int i = 0; i < 7; ++i) pose.push_back(make(3));
  return [presets, weights, pose, fps](int64_t index) {
    const float t = static_cast<float>(index / fps);
    auto eval = [t](const std::vector<Wave>& w) {
      float v = 0.0f;
      for (const Wave& x : w) v += x.amplitude * std::sin(x.omega * t + x.phase);
      return v;  // in [-1, 1]
    };
    ActorFrame f;
    MotorVector y = MotorVector::Zero();
    float total = 0.0f;
    for (size_t i = 1; i < presets.size(); ++i) {  // 0 is neutral
      const float w = std::max(0.0f, eval(weights[i]));
      y += w * presets[i].y;
      total += w;
    }
    if (total > 1.0f) y /= total;
    f.y = ClampToRange(y);
    f.y[kHeadTx] = 0.06f * eval(pose[0]);
    f.y[kHeadTy] = 0.06f * eval(pose[1]);
    f.y[kHeadScale] = 1.0f + 0.1f * eval(pose[2]);
    f.y[kHeadRoll] = 0.14f * eval(pose[3]);
    f.y[kHeadYaw] = 0.0f;
    f.y[kHeadPitch] = 0.0f;
    f.gain = 1.0f + 0.2f * eval(pose[4]);
    f.offset = 20.0f * eval(pose[5]);
    f.noise_sigma = 2.0f;
    return f;
  };
}

SyntheticActorSource::SyntheticActorSource(SyntheticActorOptions options,
                                           std::unique_ptr<FaceModel> model,
                                           std::unique_ptr<FaceRenderer> renderer, SourceInfo info)
    : options_(std::move(options)),
      model_(std::move(model)),
      renderer_(std::move(renderer)),
      info_(std::move(info)),
      rng_(options_.seed) {}

SyntheticActorSource::~SyntheticActorSource() = default;

StatusOr<std::unique_ptr<SyntheticActorSource>> SyntheticActorSource::Open(
    SyntheticActorOptions options) {
  if (!options.script) return InvalidArgument("synthetic actor: no script");
  if (options.width < 16 || options.height < 16 || !(options.fps > 0.0) ||
      options.frame_count < 0) {
    return InvalidArgument("synthetic actor: size, fps or frame count out of range");
  }
  RenderOptions render;
  render.width = options.width;
  render.height = options.height;
  render.samples = options.samples;
  MIMIC_ASSIGN_OR_RETURN(auto renderer, FaceRenderer::Create(render));
  SourceInfo info;
  info.description = "synthetic actor";
  info.width = options.width;
  info.height = options.height;
  info.fps = options.fps;
  info.frame_count = options.frame_count;
  return std::unique_ptr<SyntheticActorSource>(new SyntheticActorSource(
      std::move(options), std::make_unique<FaceModel>(), std::move(renderer), std::move(info)));
}

StatusOr<Frame> SyntheticActorSource::Draw(const ActorFrame& spec, int64_t index) {
  MIMIC_RETURN_IF_ERROR(renderer_->Render(model_->mesh(), spec.y));
  MIMIC_ASSIGN_OR_RETURN(RgbImage rgb, renderer_->ReadImage());
  const cv::Mat wrapped(rgb.height, rgb.width, CV_8UC3, rgb.bytes.data());
  cv::Mat grey;
  cv::cvtColor(wrapped, grey, cv::COLOR_RGB2GRAY);
  cv::Mat scene;
  grey.convertTo(scene, CV_32F, (kSceneHigh - kSceneLow) / 255.0, kSceneLow);
  cv::Mat lit = scene * spec.gain + spec.offset;
  if (spec.noise_sigma > 0.0f) {
    cv::Mat noise(lit.size(), CV_32F);
    rng_.fill(noise, cv::RNG::NORMAL, 0.0, spec.noise_sigma);
    lit += noise;
  }
  Frame f;
  lit.convertTo(f.grey, CV_8U);
  f.index = index;
  f.capture_time =
      static_cast<Micros>(std::llround(static_cast<double>(index) * 1e6 / options_.fps));
  GroundTruth truth;
  truth.y = spec.y;
  const Eigen::Vector2f centre =
      ProjectToPixel(renderer_->View(spec.y), renderer_->options().camera.face_centre_mm);
  // The renderer's pixel centres sit at half-integers; ours at integers.
  truth.pose.tx = centre.x() - 0.5f;
  truth.pose.ty = centre.y() - 0.5f;
  truth.pose.scale = spec.y[kHeadScale];
  truth.pose.roll = spec.y[kHeadRoll];
  truth.gain = spec.gain;
  truth.offset = spec.offset;
  truth.noise_sigma = spec.noise_sigma;
  f.truth = truth;
  return f;
}

StatusOr<Frame> SyntheticActorSource::Render(const ActorFrame& spec, int64_t index) {
  model_->Settle(spec.y);
  return Draw(spec, index);
}

StatusOr<Frame> SyntheticActorSource::Next() {
  if (AtEnd()) return EndOfStream();
  const int64_t i = next_++;
  const ActorFrame spec = options_.script(i);
  if (options_.settle) {
    model_->Settle(spec.y);
  } else {
    model_->SetActivations(spec.y);
    model_->Step(1.0 / options_.fps);
  }
  return Draw(spec, i);
}

}  // namespace mimic
