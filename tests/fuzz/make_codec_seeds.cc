// codec_seeds: writes the codec decoder fuzzer's seed corpus
// (corpus/codec_decoder_fuzzer/) from real encoder output, in the records
// codec_decoder_fuzzer.cc reads, so the seeds follow the bitstream when it
// changes. Usage:
//   build/tests/codec_seeds tests/fuzz/corpus/codec_decoder_fuzzer tests/data/cap13.mimicrec
//
// Seeds: 10-frame bundles (intra and P), one frame a bundle, a sent
// quantiser table, the linear predictor, capture times off the nominal
// clock, and a stretch of a benchmark recording coded as mimic-send codes
// it (perceptual steps, the face model's surface budget).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "common/codec/motor_codec.h"
#include "common/codec/motor_recording.h"
#include "sender/bitrate/surface_budget.h"

namespace mimic {
namespace {

// Smooth random motion with a little noise on every control.
std::vector<MotorFrame> Motion(uint64_t seed, int frames, Micros jitter_us = 0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0, 1);
  std::uniform_int_distribution<int> jitter(-static_cast<int>(jitter_us),
                                            static_cast<int>(jitter_us));
  std::array<double, kNumControls> x{}, v{};
  for (int c = 0; c < kNumControls; ++c) x[c] = Info(c).neutral;
  std::vector<MotorFrame> out;
  for (int i = 0; i < frames; ++i) {
    MotorFrame f;
    f.frame_number = static_cast<uint32_t>(i);
    f.capture_time_us = 1'000'000 + i * 33333 + (jitter_us ? jitter(rng) : 0);
    for (int c = 0; c < kNumControls; ++c) {
      const double range = Info(c).max - Info(c).min;
      v[c] = 0.9 * v[c] + 0.01 * range * n(rng);
      x[c] = std::clamp(x[c] + v[c], double{Info(c).min}, double{Info(c).max});
      f.motor[c] = static_cast<float>(x[c] + 0.003 * range * n(rng));
    }
    f.motor = ClampToRange(f.motor);
    out.push_back(f);
  }
  return out;
}

bool Write(const std::string& dir, const std::string& name, const MotorCodecConfig& config,
           const std::vector<MotorFrame>& frames) {
  MotorEncoder encoder(config);
  std::vector<EncodedBundle> bundles;
  for (const MotorFrame& f : frames) {
    for (auto& b : encoder.Push(f)) bundles.push_back(std::move(b));
  }
  if (auto b = encoder.Flush()) bundles.push_back(std::move(*b));
  std::string out;
  for (size_t i = 0; i < bundles.size(); ++i) {
    const EncodedBundle& b = bundles[i];
    out.push_back(static_cast<char>(b.frame_count | (b.starts_with_intra ? 0x80 : 0)));
    out.push_back(static_cast<char>(i == 0 ? 0 : 1));  // the next frame
    out.push_back(static_cast<char>(b.payload.size() & 0xFF));
    out.push_back(static_cast<char>(b.payload.size() >> 8));
    out += b.payload;
  }
  std::ofstream file(dir + "/" + name, std::ios::binary);
  file << out;
  return static_cast<bool>(file);
}

int Run(const std::string& dir, const std::string& recording) {
  bool ok = true;
  MotorCodecConfig low = MotorCodecConfig::LowBitrate();
  ok &= Write(dir, "low_bitrate_intra_and_p", low, Motion(1, 60));
  ok &= Write(dir, "low_latency", MotorCodecConfig::LowLatency(), Motion(2, 12));
  MotorCodecConfig fine = low;
  fine.levels.fill(1000);
  ok &= Write(dir, "fine_quantiser", fine, Motion(3, 40));
  MotorCodecConfig linear = low;
  linear.predictor = Predictor::kLinear;
  ok &= Write(dir, "linear_predictor", linear, Motion(4, 40));
  ok &= Write(dir, "jittered_times", low, Motion(5, 30, 4000));
  auto r = ReadMotorRecording(recording);
  if (!r.ok()) {
    std::fprintf(stderr, "codec_seeds: %s\n", r.status().ToString().c_str());
    return 1;
  }
  MotorCodecConfig sender = low;
  sender.intra_period_frames = kStreamIntraPeriodFrames;
  sender.frame_interval_us = static_cast<uint32_t>(std::lround(1e9 / r->frame_rate_millihz));
  sender.UsePerceptualSteps();
  sender.surface = MakeSurfaceBudget();
  r->frames.resize(std::min<size_t>(r->frames.size(), 80));
  ok &= Write(dir, "recording_surface_budget", sender, r->frames);
  return ok ? 0 : 1;
}

}  // namespace
}  // namespace mimic

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: codec_seeds OUT_DIR RECORDING (tests/data/cap13.mimicrec)\n");
    return 2;
  }
  return mimic::Run(argv[1], argv[2]);
}
