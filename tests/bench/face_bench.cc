// Cost of the face physics for one 60 Hz display frame: 1/60 s of tissue
// dynamics (3 internal steps of 1/180 s) plus rebuilding the output mesh
// (positions and normals), on the default mesh, with the face moving so
// every part (muscles, jaw, lids) is active.
#include <benchmark/benchmark.h>

#include "common/face/expressions.h"
#include "common/face/face_model.h"

namespace {

void BM_FacePhysicsFrame(benchmark::State& state) {
  mimic::FaceModel face;
  const mimic::MotorVector a = *mimic::FindExpression("surprise");
  const mimic::MotorVector b = *mimic::FindExpression("wink");
  int frame = 0;
  for (auto _ : state) {
    // Switch target twice a second so the tissue never comes to rest.
    if (frame++ % 30 == 0) face.SetActivations((frame / 30) % 2 ? a : b);
    face.Step(1.0 / 60.0);
    benchmark::DoNotOptimize(face.mesh().positions.data());
  }
}
BENCHMARK(BM_FacePhysicsFrame)->Name("face.physics_ms_per_frame")->Unit(benchmark::kMillisecond);

void BM_FaceSettle(benchmark::State& state) {
  mimic::FaceModel face;
  const mimic::MotorVector y = *mimic::FindExpression("smile");
  for (auto _ : state) {
    face.Settle(y);
    benchmark::DoNotOptimize(face.mesh().positions.data());
  }
}
BENCHMARK(BM_FaceSettle)->Name("face.settle_ms")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
