// face.render_ms: one 640x480 frame of the face under the real GL driver
// (Mesa llvmpipe under Xvfb on machines without a GPU): upload of the moved
// positions and normals, draw with 4x multisampling (and, as a second
// metric, without), resolve, and read-back
// to an RgbImage. Needs a display: deploy/bench.sh runs it through
// deploy/with-display.sh.
#include <benchmark/benchmark.h>

#include <cmath>

#include "common/render/face_renderer.h"
#include "tests/common/render/test_mesh.h"

namespace {

void RenderFrames(benchmark::State& state, int samples) {
  mimic::RenderOptions options;
  options.width = 640;
  options.height = 480;
  options.samples = samples;
  auto renderer = mimic::FaceRenderer::Create(options);
  if (!renderer.ok()) {
    state.SkipWithError(renderer.status().ToString().c_str());
    return;
  }
  const mimic::FaceMesh rest = mimic::testing::MakeTestHead().mesh;
  mimic::FaceMesh mesh = rest;
  const mimic::MotorVector y = mimic::NeutralMotorVector();
  int frame = 0;
  for (auto _ : state) {
    // Every frame the surface moves, as it does when the face is animated.
    const float wobble = 2.0f * std::sin(0.1f * static_cast<float>(frame++));
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
      mesh.positions[i].y() = rest.positions[i].y() + wobble * (rest.positions[i].y() < -60);
    }
    if (!(*renderer)->Render(mesh, y).ok()) {
      state.SkipWithError("render failed");
      return;
    }
    auto image = (*renderer)->ReadImage();
    if (!image.ok()) {
      state.SkipWithError(image.status().ToString().c_str());
      return;
    }
    benchmark::DoNotOptimize(image->bytes.data());
  }
  state.SetLabel((*renderer)->gl_description() + ", " + std::to_string((*renderer)->samples()) +
                 "x MSAA, " + std::to_string(mesh.triangles.size()) + " triangles");
}
// The shipped configuration (4x multisampling), and without multisampling
// to show what the anti-aliasing costs under a software rasterizer.
void BM_FaceRender(benchmark::State& state) { RenderFrames(state, 4); }
void BM_FaceRenderNoMsaa(benchmark::State& state) { RenderFrames(state, 1); }
BENCHMARK(BM_FaceRender)->Name("face.render_ms")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FaceRenderNoMsaa)->Name("face.render_no_msaa_ms")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
