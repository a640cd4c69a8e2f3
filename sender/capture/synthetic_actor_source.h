// SyntheticActorSource: the synthetic actor — the physically based face
// (common/face FaceModel) rendered by the OpenGL renderer (common/render,
// headless) under a scripted or random trajectory of muscle activations,
// head translation, scale and in-plane roll, lighting gain/offset and
// sensor noise. Every frame carries the ground truth it was made from: the
// motor vector Y (muscles + pose) and the face's pose in pixels.
//
// Image formation: the renderer's RGB frame is turned into grey (BT.601
// luma), mapped linearly into [40, 190] (a well-exposed face, so gain 0.7-1.3
// and offset +-30 do not clip), then
//     pixel = clamp(round(gain * scene + offset + n)),  n ~ N(0, sigma^2).
// TruePose: (tx, ty) is where the renderer puts the face centre
// (CameraOptions::face_centre_mm) in the image; scale and roll are the
// motor vector's head scale and roll.
//
// Dynamics: with `settle` the face jumps to the static equilibrium of each
// frame's activations (ground truth = what is shown); otherwise the tissue
// is stepped by 1/fps per frame and lags its activations as real skin does.
//
// Needs an X display for GL (tests run under xvfb-run, see
// deploy/with-display.sh); Open returns kUnavailable without one.
//
// Thread-safety: not thread-safe; create and use on the main thread (GLFW).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>

#include <opencv2/core.hpp>

#include "common/motor/motor_set.h"
#include "sender/capture/source.h"

namespace mimic {

class FaceModel;
class FaceRenderer;

struct ActorFrame {
  MotorVector y = NeutralMotorVector();  // muscles and head pose (motor_set.h units)
  float gain = 1.0f;
  float offset = 0.0f;       // grey levels
  float noise_sigma = 0.0f;  // grey levels
};

struct SyntheticActorOptions {
  int width = 320;
  int height = 240;
  double fps = 30.0;
  int64_t frame_count = 100;
  bool settle = false;
  uint64_t seed = 1;                                // sensor noise
  int samples = 4;                                  // renderer multisampling
  std::function<ActorFrame(int64_t index)> script;  // required
};

// A smooth random trajectory: expressions blended from the face presets
// with slowly drifting weights, a wandering head (|tx|, |ty| <= 0.06 of the
// frame, scale 0.9-1.1, roll +-8 degrees), lighting within gain 0.8-1.2,
// offset +-20, and noise sigma 2. Deterministic for a seed.
std::function<ActorFrame(int64_t)> RandomActorScript(uint64_t seed, double fps = 30.0);

class SyntheticActorSource final : public Source {
 public:
  static StatusOr<std::unique_ptr<SyntheticActorSource>> Open(SyntheticActorOptions options);
  ~SyntheticActorSource() override;

  StatusOr<Frame> Next() override;
  bool AtEnd() const override { return next_ >= options_.frame_count; }
  const SourceInfo& info() const override { return info_; }

  // Renders `spec` now (settled), without advancing the stream.
  StatusOr<Frame> Render(const ActorFrame& spec, int64_t index = 0);

 private:
  SyntheticActorSource(SyntheticActorOptions options, std::unique_ptr<FaceModel> model,
                       std::unique_ptr<FaceRenderer> renderer, SourceInfo info);
  StatusOr<Frame> Draw(const ActorFrame& spec, int64_t index);

  SyntheticActorOptions options_;
  std::unique_ptr<FaceModel> model_;
  std::unique_ptr<FaceRenderer> renderer_;
  SourceInfo info_;
  int64_t next_ = 0;
  cv::RNG rng_;
};

}  // namespace mimic
