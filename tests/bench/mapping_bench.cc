// Cost of mapping one frame's perceptual state to the motor vector (paper
// §5): every region's RBF interpolator evaluated, outputs written and
// clamped. "Typical sizes" are deliberately generous: 8 views per region
// (the paper found 3 for a whole face) and 12 calibration examples each.
#include <benchmark/benchmark.h>

#include <random>

#include "sender/map/mapper.h"

namespace {

constexpr int kViews = 8;
constexpr int kExamples = 12;

mimic::RowMatrixXf Random(int rows, int cols, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1, 1);
  mimic::RowMatrixXf m(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) m(i, j) = u(rng);
  return m;
}

mimic::PerceptualState MakeInput(std::mt19937& rng) {
  mimic::PerceptualState in;
  std::uniform_real_distribution<float> u(-1, 1);
  for (auto& x : in.x) {
    x.resize(kViews);
    for (int i = 0; i < kViews; ++i) x(i) = u(rng);
  }
  return in;
}

void RunMapper(benchmark::State& state, mimic::Coupling coupling) {
  std::mt19937 rng(42);
  std::vector<mimic::RegionInterpolator> regions;
  for (int r = 0; r < mimic::kNumFaceRegions; ++r) {
    const auto region = static_cast<mimic::FaceRegion>(r);
    auto outputs = mimic::RegionOutputs(region, coupling);
    if (outputs.empty()) continue;
    mimic::RegionInterpolator ri;
    ri.region = region;
    ri.rbf = *mimic::Rbf::Fit(Random(kExamples, kViews, rng),
                              Random(kExamples, static_cast<int>(outputs.size()), rng));
    ri.outputs = std::move(outputs);
    regions.push_back(std::move(ri));
  }
  const auto mapper = *mimic::Mapper::Create(coupling, std::move(regions));
  const mimic::PerceptualState in = MakeInput(rng);
  mimic::MotorVector y;
  for (auto _ : state) {
    benchmark::DoNotOptimize(mapper.MapScores(in.x, &y));
    benchmark::DoNotOptimize(y.data());
  }
}

void BM_MapDecoupled(benchmark::State& state) { RunMapper(state, mimic::Coupling::kDecoupled); }
BENCHMARK(BM_MapDecoupled)->Name("mapping.rbf_eval_us")->Unit(benchmark::kMicrosecond);

void BM_MapFullFace(benchmark::State& state) { RunMapper(state, mimic::Coupling::kFullFace); }
BENCHMARK(BM_MapFullFace)->Name("mapping.rbf_eval_full_face_us")->Unit(benchmark::kMicrosecond);

void BM_RbfFit(benchmark::State& state) {
  std::mt19937 rng(7);
  const auto x = Random(kExamples, kViews, rng);
  const auto y = Random(kExamples, 14, rng);
  for (auto _ : state) benchmark::DoNotOptimize(mimic::Rbf::Fit(x, y));
}
BENCHMARK(BM_RbfFit)->Name("mapping.rbf_fit_us")->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
