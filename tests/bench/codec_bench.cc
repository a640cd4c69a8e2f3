// Cost of the motor codec per frame on the committed benchmark trajectory:
// codec.encode_us (one MotorEncoder::Push per iteration; every tenth
// completes and encodes a bundle, so the mean is per frame) and
// codec.decode_us (likewise one iteration per frame, a bundle decoded when
// its first frame comes up); codec.sender_encode_us, the encoder as
// mimic-send runs it (perceptual steps and the face model's surface budget)
// on a real recording (tests/data/cap13.mimicrec), per frame likewise.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "common/codec/motor_codec.h"
#include "common/codec/motor_recording.h"
#include "sender/bitrate/surface_budget.h"

namespace {

const mimic::MotorRecording& Load(const char* path) {
  static std::map<std::string, mimic::MotorRecording> loaded;
  auto it = loaded.find(path);
  if (it != loaded.end()) return it->second;
  auto r = mimic::ReadMotorRecording(path);
  if (!r.ok()) {
    std::fprintf(stderr, "codec_bench: %s\n", r.status().ToString().c_str());
    std::exit(1);
  }
  return loaded.emplace(path, *r).first->second;
}

const mimic::MotorRecording& Trajectory() {
  static const mimic::MotorRecording rec = [] {
    auto r = mimic::ReadMotorRecording(MIMIC_SOURCE_DIR "/tests/data/performance_60s.mimicrec");
    if (!r.ok()) {
      std::fprintf(stderr, "codec_bench: %s\n", r.status().ToString().c_str());
      std::exit(1);
    }
    return *r;
  }();
  return rec;
}

void BM_Encode(benchmark::State& state) {
  const auto& frames = Trajectory().frames;
  mimic::MotorEncoder encoder(mimic::MotorCodecConfig::LowBitrate());
  uint32_t n = 0;
  for (auto _ : state) {
    mimic::MotorFrame f = frames[n % frames.size()];
    f.frame_number = n;
    f.capture_time_us = 1'000'000 + int64_t{n} * 33333;
    benchmark::DoNotOptimize(encoder.Push(f));
    encoder.reconstruction().clear();
    ++n;
  }
}
BENCHMARK(BM_Encode)->Name("codec.encode_us")->Unit(benchmark::kMicrosecond);

void BM_SenderEncode(benchmark::State& state) {
  const auto& frames = Load(MIMIC_SOURCE_DIR "/tests/data/cap13.mimicrec").frames;
  mimic::MotorCodecConfig config = mimic::MotorCodecConfig::LowBitrate();
  config.intra_period_frames = mimic::kStreamIntraPeriodFrames;
  config.frame_interval_us = 40000;
  config.UsePerceptualSteps();
  static const auto budget = mimic::MakeSurfaceBudget();  // built once, as a sender does
  config.surface = budget;
  mimic::MotorEncoder encoder(config);
  uint32_t n = 0;
  for (auto _ : state) {
    mimic::MotorFrame f = frames[n % frames.size()];
    f.frame_number = n;
    f.capture_time_us = 1'000'000 + int64_t{n} * 40000;
    benchmark::DoNotOptimize(encoder.Push(f));
    encoder.reconstruction().clear();
    ++n;
  }
}
BENCHMARK(BM_SenderEncode)->Name("codec.sender_encode_us")->Unit(benchmark::kMicrosecond);

void BM_Decode(benchmark::State& state) {
  mimic::MotorEncoder encoder(mimic::MotorCodecConfig::LowBitrate());
  std::vector<mimic::EncodedBundle> bundles;
  for (const auto& f : Trajectory().frames) {
    for (auto& b : encoder.Push(f)) bundles.push_back(std::move(b));
  }
  mimic::MotorDecoder decoder;
  size_t bundle = 0;
  uint32_t frames_left = 0;  // frames of the last decoded bundle not yet "consumed"
  for (auto _ : state) {
    // One iteration per frame: a bundle is decoded when its first frame
    // comes up, so the mean time per iteration is the cost per frame.
    if (frames_left == 0) {
      if (bundle == bundles.size()) {  // wrap: start over from the first intra bundle
        decoder.Reset();
        bundle = 0;
      }
      auto out = decoder.Decode(bundles[bundle]);
      if (!out.ok()) {
        state.SkipWithError(out.status().ToString().c_str());
        break;
      }
      benchmark::DoNotOptimize(out->frames.data());
      frames_left = bundles[bundle].frame_count;
      ++bundle;
    }
    --frames_left;
  }
}
BENCHMARK(BM_Decode)->Name("codec.decode_us")->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
