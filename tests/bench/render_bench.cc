// face.render_ms: one 640x480 frame of the default face under the real GL
// driver (Mesa llvmpipe under Xvfb on machines without a GPU) in the
// receiver's configuration (mimic-recv defaults to --samples 1): upload of
// the moved positions and normals, draw, and read-back to an RgbImage.
// face.render_msaa4_ms is the same with 4x multisampling and its resolve,
// what mimic-face uses for stills. Each also reports the CPU time of the
// whole process per frame (all of llvmpipe's threads), which does not
// depend on how busy the machine is the way wall time does. Needs a
// display: deploy/bench.sh runs it through deploy/with-display.sh.
#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <string>
#include <vector>

#include "common/face/expressions.h"
#include "common/face/face_model.h"
#include "common/render/face_renderer.h"

namespace {

double ProcessCpuMs() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return (u.ru_utime.tv_sec + u.ru_stime.tv_sec) * 1e3 +
         (u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-3;
}

void RenderFrames(benchmark::State& state, int samples, const char* cpu_counter) {
  mimic::RenderOptions options;
  options.width = 640;
  options.height = 480;
  options.samples = samples;
  auto renderer = mimic::FaceRenderer::Create(options);
  if (!renderer.ok()) {
    state.SkipWithError(renderer.status().ToString().c_str());
    return;
  }
  // Two settled shapes of the default face, alternated so that every frame
  // uploads new positions and normals, as an animated face does; the
  // physics itself is not timed here (face.physics_ms_per_frame is).
  mimic::FaceModel model;
  std::vector<mimic::FaceMesh> meshes;
  for (const char* name : {"neutral", "smile"}) {
    model.Settle(*mimic::FindExpression(name));
    meshes.push_back(model.mesh());
  }
  const mimic::MotorVector y = mimic::NeutralMotorVector();
  // One frame of each shape first: llvmpipe compiles its shader variants at
  // the first draw (~0.1 s of CPU), which is not a per-frame cost.
  for (const mimic::FaceMesh& mesh : meshes) {
    if (!(*renderer)->Render(mesh, y).ok() || !(*renderer)->ReadImage().ok()) {
      state.SkipWithError("warm-up frame failed");
      return;
    }
  }
  size_t frame = 0;
  const double cpu_start = ProcessCpuMs();
  for (auto _ : state) {
    const mimic::FaceMesh& mesh = meshes[frame++ % meshes.size()];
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
  state.counters[cpu_counter] =
      (ProcessCpuMs() - cpu_start) / static_cast<double>(state.iterations());
  state.SetLabel((*renderer)->gl_description() + ", " + std::to_string((*renderer)->samples()) +
                 "x MSAA, " + std::to_string(meshes[0].triangles.size()) + " triangles");
}
// The receiver's live configuration (no multisampling) and the stills'
// 4x multisampling, to show what the anti-aliasing costs under a software
// rasterizer.
void BM_FaceRender(benchmark::State& state) {
  RenderFrames(state, 1, "face.render_process_cpu_ms");
}
void BM_FaceRenderMsaa4(benchmark::State& state) {
  RenderFrames(state, 4, "face.render_msaa4_process_cpu_ms");
}
BENCHMARK(BM_FaceRender)->Name("face.render_ms")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FaceRenderMsaa4)->Name("face.render_msaa4_ms")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
