// Cost of analysing one 320x240 frame: all six region networks, three views
// each (the paper's count), on one core.
//   sender.analyze_ms             the tracker's hybrid search (Tracker::Process,
//                                 including the pyramid)
//   sender.analyze_bruteforce_ms  every unit (view x scale x roll) of every
//                                 region by cv::matchTemplate over the same
//                                 search windows
// Iterations cycle through a 60-frame clip of the photo actor moving
// (translation, scale, roll, noise); the metrics are the median frame.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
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
  // Every region's units as images, for the brute-force reference.
  std::array<CorrelationNetwork::DenseUnits, kNumFaceRegions> dense;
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
    for (int r = 0; r < kNumFaceRegions; ++r) {
      s->dense[r] = s->tracker->network(static_cast<FaceRegion>(r)).BuildDenseUnits();
    }
    return s;
  }();
  return *setup;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// One frame of the fast tracker.
double FastFrame(Setup& s, size_t i) {
  const auto t0 = std::chrono::steady_clock::now();
  auto state = s.tracker->Process(s.clip[i]);
  benchmark::DoNotOptimize(state);
  return Seconds(t0);
}

// One frame of the brute-force reference, in the tracker's search windows
// (around the previous frame's face and where it puts the parts).
double BruteForceFrame(Setup& s, size_t i, ImagePyramid* pyramid) {
  const Tracker& tracker = *s.tracker;
  const TrackerOptions& o = tracker.options();
  const float window = static_cast<float>(tracker.face_window().width);
  int levels = 1;
  for (int r = 0; r < kNumFaceRegions; ++r) {
    levels = std::max(levels, tracker.network(static_cast<FaceRegion>(r)).levels_needed());
  }
  const PerceptualState& prev = s.states[(i + s.clip.size() - 1) % s.clip.size()];
  const auto t0 = std::chrono::steady_clock::now();
  pyramid->Build(s.clip[i].grey, levels);
  NetworkResult face = tracker.network(FaceRegion::kFace)
                           .SearchBruteForce(*pyramid, s.dense[0], prev.face,
                                             o.face_search_radius * window * prev.face.scale);
  for (int r = 1; r < kNumFaceRegions; ++r) {
    const FaceRegion region = static_cast<FaceRegion>(r);
    NetworkResult part = tracker.network(region).SearchBruteForce(
        *pyramid, s.dense[r], tracker.PartPrior(region, face.transform),
        o.part_search_radius * window * face.transform.scale);
    benchmark::DoNotOptimize(part);
  }
  return Seconds(t0);
}

// Google Benchmark's own time is the mean per frame ("..._loop_ms"); the
// metric the issue asks for is the median frame, reported as a counter
// named sender.analyze_ms (bench_collect.py passes dotted counters through).
void BM_Analyze(benchmark::State& state) {
  Setup& s = GetSetup();
  std::vector<double> times;
  size_t i = 0;
  for (auto _ : state) times.push_back(FastFrame(s, i++ % s.clip.size()));
  state.counters["sender.analyze_ms"] = Median(times) * 1e3;
}
BENCHMARK(BM_Analyze)->Name("sender.analyze_loop_ms")->Unit(benchmark::kMillisecond);

void BM_AnalyzeBruteForce(benchmark::State& state) {
  Setup& s = GetSetup();
  ImagePyramid pyramid;
  std::vector<double> brute, fast;
  size_t i = 0;
  for (auto _ : state) {
    const size_t frame = i++ % s.clip.size();
    brute.push_back(BruteForceFrame(s, frame, &pyramid));
    state.PauseTiming();
    fast.push_back(FastFrame(s, frame));
    state.ResumeTiming();
  }
  state.counters["sender.analyze_bruteforce_ms"] = Median(brute) * 1e3;
  state.counters["sender.analyze_speedup_ratio"] = Median(brute) / Median(fast);
}
BENCHMARK(BM_AnalyzeBruteForce)
    ->Name("sender.analyze_bruteforce_loop_ms")
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mimic

BENCHMARK_MAIN();
