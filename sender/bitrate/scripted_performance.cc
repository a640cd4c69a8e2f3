#include "sender/bitrate/scripted_performance.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

namespace mimic {
namespace {

constexpr double kPi = 3.14159265358979323846;

class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}
  // Uniform in [0, 1) from the top 53 bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1;
    do u1 = Uniform();
    while (u1 <= 0.0);
    const double u2 = Uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2 * kPi * u2);
    has_spare_ = true;
    return r * std::cos(2 * kPi * u2);
  }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0;
};

double SmoothStep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

// Expression targets: muscle activations of each held expression.
MotorVector Expression(int which) {
  MotorVector e = MotorVector::Zero();
  switch (which) {
    case 1:  // smile (with the eye squint of a felt smile)
      e[kZygomaticMajorL] = 0.70f;
      e[kZygomaticMajorR] = 0.65f;
      e[kRisoriusL] = 0.25f;
      e[kRisoriusR] = 0.25f;
      e[kOrbicularisOculiL] = 0.30f;
      e[kOrbicularisOculiR] = 0.30f;
      e[kLevatorLabiiSuperiorisL] = 0.15f;
      e[kLevatorLabiiSuperiorisR] = 0.15f;
      break;
    case 2:  // surprise: brows up, jaw dropped a little
      e[kFrontalisInnerL] = 0.80f;
      e[kFrontalisInnerR] = 0.80f;
      e[kFrontalisOuterL] = 0.70f;
      e[kFrontalisOuterR] = 0.75f;
      e[kJawOpen] = 0.20f;
      break;
    case 3:  // frown: brows drawn, mouth corners down
      e[kCorrugatorL] = 0.70f;
      e[kCorrugatorR] = 0.70f;
      e[kDepressorAnguliOrisL] = 0.55f;
      e[kDepressorAnguliOrisR] = 0.60f;
      e[kMentalis] = 0.30f;
      e[kLevatorLabiiAlaequeNasiL] = 0.20f;
      e[kLevatorLabiiAlaequeNasiR] = 0.20f;
      break;
    default:  // neutral
      break;
  }
  return e;
}

}  // namespace

MotorRecording GeneratePerformance(const PerformanceOptions& o) {
  Rng rng(o.seed);
  const int frames = static_cast<int>(std::lround(o.duration_s * o.frame_rate));
  const double dt = 1.0 / o.frame_rate;

  // Expression schedule: a new expression every 5 s, never the same twice.
  std::vector<int> expressions;
  const int segments = static_cast<int>(std::ceil(o.duration_s / 5.0)) + 1;
  int current = 0;
  for (int i = 0; i < segments; ++i) {
    expressions.push_back(current);
    int next;
    do next = static_cast<int>(rng.Uniform() * 4) % 4;
    while (next == current);
    current = next;
  }
  // Blink times: intervals uniform in [2, 6] s.
  std::vector<double> blinks;
  for (double t = rng.Uniform(1.0, 3.0); t < o.duration_s + 1; t += rng.Uniform(2.0, 6.0)) {
    blinks.push_back(t);
  }
  // Phrases: speech for 2-6 s, pauses of 0.5-1.5 s.
  std::vector<std::pair<double, double>> phrases;
  for (double t = rng.Uniform(0.3, 1.0); t < o.duration_s;) {
    const double len = rng.Uniform(2.0, 6.0);
    phrases.emplace_back(t, t + len);
    t += len + rng.Uniform(0.5, 1.5);
  }
  // Head motion: per pose control, three slow sinusoids.
  struct Wave {
    double amplitude, frequency, phase;
  };
  std::array<std::array<Wave, 3>, kNumPose> waves;
  const std::array<double, kNumPose> pose_amplitude = {0.02, 0.015, 0.03, 0.04, 0.08, 0.05};
  for (int p = 0; p < kNumPose; ++p) {
    for (auto& w : waves[p]) {
      w.amplitude = pose_amplitude[p] * rng.Uniform(0.3, 1.0);
      w.frequency = rng.Uniform(0.05, 0.6);
      w.phase = rng.Uniform(0, 2 * kPi);
    }
  }

  MotorRecording rec;
  rec.frame_rate_millihz = static_cast<uint32_t>(std::lround(o.frame_rate * 1000));
  rec.frames.reserve(frames);
  double phase = 0, syllable_open = 0.4, syllable_round = 0.0;
  std::array<double, kNumControls> jitter{};
  const double innovation = std::sqrt(1 - o.jitter_correlation * o.jitter_correlation);
  for (int c = 0; c < kNumControls; ++c) jitter[c] = rng.Normal() * o.jitter_sigma;

  for (int i = 0; i < frames; ++i) {
    const double t = i * dt;
    MotorVector v = NeutralMotorVector();

    // Expression, eased over 0.4 s after each 5 s boundary.
    const int seg = std::min(static_cast<int>(t / 5.0), segments - 1);
    const double ease = SmoothStep((t - seg * 5.0) / 0.4);
    const MotorVector from = Expression(seg > 0 ? expressions[seg - 1] : expressions[0]);
    const MotorVector to = Expression(expressions[seg]);
    v.head<kNumMuscles>() = (from + (to - from) * static_cast<float>(ease)).head<kNumMuscles>();

    // Speech: a syllable oscillator at 3-5 Hz inside phrases.
    double envelope = 0;
    for (const auto& [start, end] : phrases) {
      envelope = std::max(envelope, SmoothStep((t - start) / 0.15) * SmoothStep((end - t) / 0.15));
    }
    const double rate = 4.0 + 0.8 * std::sin(2 * kPi * t / 7.3) + 0.2 * std::sin(2 * kPi * t / 2.9);
    const double prev_phase = phase;
    phase += 2 * kPi * rate * dt;
    if (std::floor(phase / (2 * kPi)) != std::floor(prev_phase / (2 * kPi))) {
      syllable_open = rng.Uniform(0.15, 0.55);  // a new syllable
      syllable_round = rng.Uniform() < 0.3 ? rng.Uniform(0.2, 0.6) : 0.0;
    }
    const double open = envelope * syllable_open * (0.5 - 0.5 * std::cos(phase));
    v[kJawOpen] += static_cast<float>(open);
    v[kDepressorLabiiInferioris] += static_cast<float>(0.6 * open);
    v[kLevatorLabiiSuperiorisL] += static_cast<float>(0.25 * open);
    v[kLevatorLabiiSuperiorisR] += static_cast<float>(0.25 * open);
    v[kOrbicularisOris] +=
        static_cast<float>(envelope * syllable_round * (0.5 + 0.5 * std::sin(phase)));
    v[kMentalis] += static_cast<float>(envelope * 0.3 * std::max(0.0, std::cos(phase)) *
                                       (0.5 - 0.5 * std::cos(phase * 0.5)));

    // Blinks: 100 ms closing, 150 ms opening.
    double lid = 0;
    for (double b : blinks) {
      const double u = t - b;
      if (u >= 0 && u < 0.1) lid = std::max(lid, SmoothStep(u / 0.1));
      if (u >= 0.1 && u < 0.25) lid = std::max(lid, 1 - SmoothStep((u - 0.1) / 0.15));
    }
    v[kUpperEyelidL] += static_cast<float>(lid);
    v[kUpperEyelidR] += static_cast<float>(lid);

    // Head: slow sinusoids plus a small nod with the speech.
    for (int p = 0; p < kNumPose; ++p) {
      double x = 0;
      for (const Wave& w : waves[p])
        x += w.amplitude * std::sin(2 * kPi * w.frequency * t + w.phase);
      v[kNumMuscles + p] += static_cast<float>(x);
    }
    v[kHeadPitch] += static_cast<float>(0.02 * open);

    // Tracker jitter, AR(1) with stationary deviation jitter_sigma.
    for (int c = 0; c < kNumControls; ++c) {
      jitter[c] = o.jitter_correlation * jitter[c] + innovation * o.jitter_sigma * rng.Normal();
      const double scale = Info(c).max - Info(c).min;
      v[c] += static_cast<float>(jitter[c] * scale);
    }

    MotorFrame f;
    f.frame_number = static_cast<uint32_t>(i);
    f.capture_time_us = o.start_time_us + static_cast<Micros>(std::llround(i * 1e6 / o.frame_rate));
    f.motor = ClampToRange(v);
    rec.frames.push_back(f);
  }
  return rec;
}

}  // namespace mimic
