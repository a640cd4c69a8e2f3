// Cost of analysing one 320x240 frame: all six region networks, three views
// each (the paper's count), on one core.
//   sender.analyze_ms             the tracker's hybrid search (Tracker::Process,
//                                 including the pyramid)
//   sender.analyze_bruteforce_ms  every unit (view x scale x roll) of every
//                                 region by cv::matchTemplate over the same
//                                 search windows
// Each benchmark iteration analyses a 60-frame clip of the photo actor
// moving (translation, scale, roll, noise) and reports the median frame.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include <opencv2/core.hpp>

#include "sender/track/tracker.h"
#include "tests/sender/track/still_actor.h"

namespace mimic {
namespace {

constexpr int kClipFrames = 60;
constexpr int kViewsPerRegion = 3;

struct Setup {
  std::unique_ptr<Tracker> tracker;
  std::vector<Frame> clip;
  std::vector<PerceptualState> states;  // the fast tracker's result per frame
};

ActorState Moving(int64_t i) {
  ActorState s = testing::Neutral();
  const float a = 2.0f * 3.14159265f * i / kClipFrames;
  s.pose.tx += 20.0f * std::sin(a);
  s.pose.ty += 10.0f * std::sin(2.0f * a);
  s.pose.scale = 1.0f + 0.1f * std::sin(a);
  s.pose.roll = 0.1f * std::sin(a);
  s.noise_sigma = 2.0f;
  return s;
}

Setup& GetSetup() {
  static Setup* setup = [] {
    cv::setNumThreads(1);
    auto* s = new Setup;
    TrackerOptions o;
    o.roi = testing::RoiOf(testing::Neutral());
    // Views: neutral, smile, surprise clustered with a high theta and a cap,
    // so every region ends with kViewsPerRegion views.
    o.learn = true;
    o.theta = 0.999f;
    o.max_views = kViewsPerRegion;
    s->tracker = std::move(Tracker::Create(o)).value();
    auto trainer = testing::MakeActor(
        [](int64_t i) {
          ActorState a = testing::Neutral();
          a.smile = i == 1 ? 1.0f : 0.0f;
          a.surprise = i == 2 ? 1.0f : 0.0f;
          return a;
        },
        3);
    while (!trainer->AtEnd()) (void)s->tracker->Process(std::move(trainer->Next()).value());
    s->tracker->set_learning(false);
    auto actor = testing::MakeActor(Moving, kClipFrames);
    while (!actor->AtEnd()) s->clip.push_back(std::move(actor->Next()).value());
    for (const Frame& f : s->clip) s->states.push_back(std::move(s->tracker->Process(f)).value());
    return s;
  }();
  return *setup;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

std::vector<double> FastFrameTimes(Setup& s) {
  std::vector<double> seconds;
  for (const Frame& f : s.clip) {
    const auto t0 = std::chrono::steady_clock::now();
    auto state = s.tracker->Process(f);
    benchmark::DoNotOptimize(state);
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return seconds;
}

std::vector<double> BruteForceFrameTimes(Setup& s) {
  const Tracker& tracker = *s.tracker;
  const TrackerOptions& o = tracker.options();
  const float window = static_cast<float>(tracker.face_window().width);
  int levels = 1;
  for (int r = 0; r < kNumFaceRegions; ++r) {
    levels = std::max(levels, tracker.network(static_cast<FaceRegion>(r)).levels_needed());
  }
  ImagePyramid pyramid;
  std::vector<double> seconds;
  for (size_t i = 0; i < s.clip.size(); ++i) {
    // The same search windows as the tracker: around the previous frame's face.
    const PerceptualState& prev = s.states[(i + s.clip.size() - 1) % s.clip.size()];
    const auto t0 = std::chrono::steady_clock::now();
    pyramid.Build(s.clip[i].grey, levels);
    NetworkResult face = tracker.network(FaceRegion::kFace)
                             .SearchBruteForce(pyramid, prev.face,
                                               o.face_search_radius * window * prev.face.scale);
    for (int r = 1; r < kNumFaceRegions; ++r) {
      const FaceRegion region = static_cast<FaceRegion>(r);
      NetworkResult part = tracker.network(region).SearchBruteForce(
          pyramid, tracker.PartPrior(region, face.transform),
          o.part_search_radius * window * face.transform.scale);
      benchmark::DoNotOptimize(part);
    }
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return seconds;
}

void BM_Analyze(benchmark::State& state) {
  Setup& s = GetSetup();
  for (auto _ : state) state.SetIterationTime(Median(FastFrameTimes(s)));
}
BENCHMARK(BM_Analyze)->Name("sender.analyze_ms")->UseManualTime()->Unit(benchmark::kMillisecond);

void BM_AnalyzeBruteForce(benchmark::State& state) {
  Setup& s = GetSetup();
  double fast = 0.0, brute = 0.0;
  for (auto _ : state) {
    brute = Median(BruteForceFrameTimes(s));
    state.SetIterationTime(brute);
    state.PauseTiming();
    fast = Median(FastFrameTimes(s));
    state.ResumeTiming();
  }
  state.counters["sender.analyze_speedup_ratio"] = brute / fast;
}
BENCHMARK(BM_AnalyzeBruteForce)
    ->Name("sender.analyze_bruteforce_ms")
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace
}  // namespace mimic

BENCHMARK_MAIN();
