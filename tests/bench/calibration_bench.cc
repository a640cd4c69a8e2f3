// Cost of calibrating from a 300-frame clip (10 s at 30 fps; model-driven,
// six targets): tracking with view clustering on every frame, re-scoring
// the labelled frames against the final views, pairing and fitting the
// interpolators, and building the profile. The frames are rendered once
// beforehand by the still-photo synthetic actor, so only calibration is
// timed. Target: <= 5 s.
#include <benchmark/benchmark.h>

#include <vector>

#include "common/face/face_model.h"
#include "sender/calib/calibrator.h"
#include "sender/calib/session.h"
#include "sender/capture/still_actor_source.h"

namespace {

constexpr int kFrames = 300;
constexpr double kFps = 30.0;

struct Clip {
  std::vector<mimic::Frame> frames;
  std::vector<int> labels;
  std::vector<mimic::CalibrationTarget> targets;
};

const Clip& GetClip() {
  static const Clip clip = [] {
    Clip c;
    const struct { const char* name; float smile, surprise; } kSteps[] = {
        {"neutral", 0, 0}, {"smile_half", 0.5f, 0}, {"smile", 1, 0},
        {"surprise_half", 0, 0.5f}, {"surprise", 0, 1}, {"neutral_again", 0, 0}};
    std::vector<float> smile, surprise;
    for (const auto& s : kSteps) {
      mimic::MotorVector y = mimic::NeutralMotorVector();
      y[mimic::kZygomaticMajorL] = y[mimic::kZygomaticMajorR] = s.smile;
      y[mimic::kFrontalisInnerL] = y[mimic::kFrontalisInnerR] = s.surprise;
      c.targets.push_back({s.name, y});
      smile.push_back(s.smile);
      surprise.push_back(s.surprise);
    }
    mimic::SessionOptions so;
    so.countdown_s = 0.5;
    so.hold_s = kFrames / kFps / c.targets.size() - so.countdown_s;
    so.settle_s = 0.2;
    const auto session = *mimic::ModelDrivenSession::Create(c.targets, so);
    mimic::StillActorOptions ao;
    ao.image_path = "/usr/share/doc/facedetect/examples/grace_hopper_512x512.jpg";
    ao.frame_count = kFrames;
    ao.script = [&](int64_t i) {
      mimic::ActorState st;
      st.pose.tx = 159;
      st.pose.ty = 119;
      st.noise_sigma = 4;
      const auto step = session.At(i / kFps);
      const int k = step.target < 0 ? 5 : step.target;
      const int from = k > 0 ? k - 1 : 0;
      const float a = step.phase == mimic::ModelDrivenSession::Phase::kCountdown
                          ? static_cast<float>(1 - step.remaining_s / so.countdown_s)
                          : 1.0f;
      st.smile = smile[from] + a * (smile[k] - smile[from]);
      st.surprise = surprise[from] + a * (surprise[k] - surprise[from]);
      return st;
    };
    auto actor = std::move(mimic::StillActorSource::Open(ao)).value();
    while (!actor->AtEnd()) {
      mimic::Frame f = *actor->Next();
      f.grey = f.grey.clone();
      c.labels.push_back(session.LabelFor(f.capture_time * 1e-6));
      c.frames.push_back(std::move(f));
    }
    return c;
  }();
  return clip;
}

void BM_Calibrate300(benchmark::State& state) {
  const Clip& clip = GetClip();
  mimic::CalibratorOptions o;
  o.tracker.roi = cv::Rect(104, 64, 111, 111);
  for (auto _ : state) {
    auto calibrator = std::move(mimic::Calibrator::Create(o)).value();
    for (size_t i = 0; i < clip.frames.size(); ++i) {
      if (!calibrator->AddFrame(clip.frames[i], clip.labels[i]).ok()) state.SkipWithError("frame");
    }
    auto result = calibrator->FinishModelDriven(clip.targets);
    if (!result.ok()) state.SkipWithError(result.status().ToString().c_str());
    benchmark::DoNotOptimize(result);
  }
}
BENCHMARK(BM_Calibrate300)
    ->Name("mapping.calibration_300_frames_ms")
    ->Unit(benchmark::kMillisecond);

// The same clip calibrated user-driven (no labels): tracking with
// clustering, re-scoring every frame, dense flow for each view's frame and
// each region's farthest frame, the bounded least-squares fits. The face
// model's muscle fields are computed once outside the loop (a property of
// the face model, not of the clip).
void BM_CalibrateUserDriven300(benchmark::State& state) {
  const Clip& clip = GetClip();
  static const mimic::MuscleFields fields = mimic::MuscleFieldsFromModel(mimic::FaceModel());
  mimic::CalibratorOptions o;
  o.tracker.roi = cv::Rect(104, 64, 111, 111);
  for (auto _ : state) {
    auto calibrator = std::move(mimic::Calibrator::Create(o)).value();
    for (const mimic::Frame& frame : clip.frames) {
      if (!calibrator->AddFrame(frame, -1, true).ok()) state.SkipWithError("frame");
    }
    auto result = calibrator->FinishUserDriven(fields);
    if (!result.ok()) state.SkipWithError(result.status().ToString().c_str());
    benchmark::DoNotOptimize(result);
  }
}
BENCHMARK(BM_CalibrateUserDriven300)
    ->Name("mapping.calibration_user_driven_300_frames_ms")
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
