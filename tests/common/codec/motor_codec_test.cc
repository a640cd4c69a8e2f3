#include "common/codec/motor_codec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

namespace mimic {
namespace {

constexpr Micros kStart = 5'000'000;
constexpr uint32_t kInterval = 33333;

// Smooth random motion on every control plus white noise: a stand-in for a
// tracked face that exercises every part of the bitstream.
std::vector<MotorFrame> RandomPerformance(uint64_t seed, int frames, double noise = 0.01,
                                          uint32_t first_frame = 0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0, 1);
  std::vector<MotorFrame> out;
  std::array<double, kNumControls> x{}, v{};
  for (int c = 0; c < kNumControls; ++c) x[c] = Info(c).neutral;
  for (int i = 0; i < frames; ++i) {
    MotorFrame f;
    f.frame_number = first_frame + static_cast<uint32_t>(i);
    f.capture_time_us = kStart + static_cast<Micros>(i) * kInterval;
    for (int c = 0; c < kNumControls; ++c) {
      const double range = Info(c).max - Info(c).min;
      v[c] = 0.9 * v[c] + 0.01 * range * n(rng);
      x[c] = std::clamp(x[c] + v[c], double{Info(c).min}, double{Info(c).max});
      f.motor[c] = static_cast<float>(x[c] + noise * range * n(rng));
    }
    f.motor = ClampToRange(f.motor);
    out.push_back(f);
  }
  return out;
}

std::vector<EncodedBundle> EncodeAll(MotorEncoder& enc, const std::vector<MotorFrame>& frames) {
  std::vector<EncodedBundle> bundles;
  for (const auto& f : frames) {
    for (auto& b : enc.Push(f)) bundles.push_back(std::move(b));
  }
  if (auto b = enc.Flush()) bundles.push_back(std::move(*b));
  return bundles;
}

bool SameBits(const MotorVector& a, const MotorVector& b) {
  return std::memcmp(a.data(), b.data(), sizeof(float) * kNumControls) == 0;
}

TEST(MotorCodecTest, DecoderReproducesEncoderReconstructionBitExactly) {
  for (Predictor p : {Predictor::kPrevious, Predictor::kLinear, Predictor::kNone}) {
    for (int n : {1, 7, 10, 30}) {
      MotorCodecConfig config;
      config.frames_per_bundle = n;
      config.predictor = p;
      MotorEncoder enc(config);
      const auto frames = RandomPerformance(n * 10 + static_cast<int>(p), 400);
      const auto bundles = EncodeAll(enc, frames);
      MotorDecoder dec;
      std::vector<MotorFrame> decoded;
      for (const auto& b : bundles) {
        auto out = dec.Decode(b);
        ASSERT_TRUE(out.ok()) << out.status().ToString();
        decoded.insert(decoded.end(), out->frames.begin(), out->frames.end());
      }
      const auto& recon = enc.reconstruction();
      ASSERT_EQ(decoded.size(), frames.size());
      ASSERT_EQ(recon.size(), frames.size());
      for (size_t i = 0; i < frames.size(); ++i) {
        EXPECT_EQ(decoded[i].frame_number, frames[i].frame_number);
        EXPECT_EQ(decoded[i].capture_time_us, recon[i].capture_time_us);
        EXPECT_TRUE(SameBits(decoded[i].motor, recon[i].motor)) << "frame " << i;
      }
    }
  }
}

TEST(MotorCodecTest, QuantisationErrorIsAtMostHalfAStepForEveryControl) {
  for (int levels : {kMinLevels, 100, kDefaultLevels, 1000, kMaxLevels}) {
    MotorCodecConfig config;
    config.levels.fill(static_cast<uint16_t>(levels));
    MotorEncoder enc(config);
    const auto frames = RandomPerformance(levels, 300, 0.05);
    const auto bundles = EncodeAll(enc, frames);
    MotorDecoder dec;
    size_t i = 0;
    for (const auto& b : bundles) {
      auto out = dec.Decode(b);
      ASSERT_TRUE(out.ok()) << out.status().ToString();
      for (const auto& f : out->frames) {
        for (int c = 0; c < kNumControls; ++c) {
          const double range = double{Info(c).max} - Info(c).min;
          const double half_step = range / levels / 2;
          // Float storage of the reconstruction adds at most half an ulp.
          const double ulp = std::abs(double{f.motor[c]}) * 0x1.0p-24;
          EXPECT_LE(std::abs(double{f.motor[c]} - frames[i].motor[c]), half_step + ulp)
              << Info(c).name << " levels " << levels << " frame " << i;
        }
        ++i;
      }
    }
    EXPECT_EQ(i, frames.size());
  }
}

// The perceptual quantiser: the intra bundle names the table with a flag
// (no 60-byte table), the decoder stays bit-exact, and every value is
// within its dead zone or half a step of the input, whichever is larger.
TEST(MotorCodecTest, PerceptualStepsAndDeadZonesBoundTheErrorAndStayBitExact) {
  for (int n : {1, 10}) {
    MotorCodecConfig config;
    config.frames_per_bundle = n;
    config.UsePerceptualSteps();
    MotorEncoder enc(config);
    const auto frames = RandomPerformance(77 + n, 400, 0.01);
    const auto bundles = EncodeAll(enc, frames);
    MotorDecoder dec;
    size_t i = 0;
    for (const auto& b : bundles) {
      if (b.starts_with_intra) {
        EXPECT_EQ(b.payload[0] & 0x24, 0x20) << "flag, no table";
      }
      auto out = dec.Decode(b);
      ASSERT_TRUE(out.ok()) << out.status().ToString();
      for (const auto& f : out->frames) {
        EXPECT_TRUE(SameBits(f.motor, enc.reconstruction()[i].motor)) << "frame " << i;
        for (int c = 0; c < kNumControls; ++c) {
          const double range = double{Info(c).max} - Info(c).min;
          const double bound = std::max<double>(config.dead_zone[c], range / config.levels[c] / 2);
          const double ulp = std::abs(double{f.motor[c]}) * 0x1.0p-23;
          EXPECT_LE(std::abs(double{f.motor[c]} - frames[i].motor[c]), bound + ulp)
              << Info(c).name << " frame " << i;
        }
        ++i;
      }
    }
    EXPECT_EQ(i, frames.size());
  }
}

TEST(MotorCodecTest, ADeadZoneMakesStillJitterOnTheFaceCheap) {
  // A still face: every control at a fixed value plus tracker jitter of
  // 0.002 of its range. Head pose has no dead zone: compare the face.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0, 0.002);
  std::vector<MotorFrame> jittery;
  for (int i = 0; i < 600; ++i) {
    MotorFrame f;
    f.frame_number = static_cast<uint32_t>(i);
    f.capture_time_us = kStart + i * kInterval;
    for (int c = 0; c < kNumControls; ++c) {
      const double range = Info(c).max - Info(c).min;
      f.motor[c] = static_cast<float>(Info(c).min + (0.3 + n(rng)) * range);
    }
    jittery.push_back(f);
  }
  MotorCodecConfig plain;
  plain.levels = kPerceptualLevels;
  MotorCodecConfig dead = plain;
  dead.dead_zone = kPerceptualDeadZone;
  MotorEncoder a(plain), b(dead);
  EncodeAll(a, jittery);
  EncodeAll(b, jittery);
  double face_a = 0, face_b = 0;
  for (int c = 0; c < kNumMuscles; ++c) {
    face_a += a.stats().control_bits[c];
    face_b += b.stats().control_bits[c];
  }
  EXPECT_LT(face_b, face_a * 3 / 4);
  EXPECT_LT(b.stats().payload_bytes, a.stats().payload_bytes);
}

// ---- the joint surface bound -----------------------------------------------

// A stand-in for the face (the codec links none): each face control moves
// a vertex of its own by its perceptual gain, along x; the mouth controls
// also move one shared vertex, by `shared` of their gain, so their errors
// add up there.
std::shared_ptr<SurfaceBudget> ToyBudget(double bound_mm, float shared = 0.5f) {
  auto b = std::make_shared<SurfaceBudget>();
  b->bound_mm = bound_mm;
  b->vertex_count = kNumMuscles + 1;
  for (int c = 0; c < kNumMuscles; ++c) {
    const auto g = static_cast<float>(kPerceptualGainMm[c]);
    b->gain_mm[c] = g;
    b->fields[c].push_back({c, {g, 0.f, 0.f}});
    if (Info(c).region == Region::kMouth)
      b->fields[c].push_back({kNumMuscles, {shared * g, 0.f, 0.f}});
  }
  return b;
}

// The toy surface's linear error: the largest |sum_c e_c F_c(v)|.
double ToyError(const SurfaceBudget& b, const MotorVector& input, const MotorVector& decoded) {
  std::vector<double> x(b.vertex_count, 0.0);
  for (int c = 0; c < kNumMuscles; ++c) {
    for (const auto& e : b.fields[c]) x[e.vertex] += (double{decoded[c]} - input[c]) * e.d[0];
  }
  double worst = 0;
  for (double v : x) worst = std::max(worst, std::abs(v));
  return worst;
}

std::vector<MotorFrame> DecodeAll(const std::vector<EncodedBundle>& bundles) {
  MotorDecoder dec;
  std::vector<MotorFrame> out;
  for (const auto& b : bundles) {
    auto d = dec.Decode(b);
    EXPECT_TRUE(d.ok()) << d.status().ToString();
    if (d.ok()) out.insert(out.end(), d->frames.begin(), d->frames.end());
  }
  return out;
}

// Every face control may err by up to the bound where it alone moves the
// surface, but where several do their errors share it; the decoder, which
// never sees the budget, stays bit-exact.
TEST(MotorCodecTest, ASurfaceBudgetHoldsTheJointErrorWithinItsBoundAndStaysBitExact) {
  for (int n : {1, 10}) {
    MotorCodecConfig config;
    config.frames_per_bundle = n;
    config.UsePerceptualSteps();
    config.surface = ToyBudget(0.25);
    MotorEncoder enc(config);
    const auto frames = RandomPerformance(31 + n, 400, 0.01);
    const auto decoded = DecodeAll(EncodeAll(enc, frames));
    ASSERT_EQ(decoded.size(), frames.size());
    EXPECT_EQ(enc.stats().bound_misses, 0);
    double worst_alone = 0;
    for (size_t i = 0; i < frames.size(); ++i) {
      EXPECT_TRUE(SameBits(decoded[i].motor, enc.reconstruction()[i].motor)) << "frame " << i;
      EXPECT_LE(ToyError(*config.surface, frames[i].motor, decoded[i].motor), 0.25 + 1e-5)
          << "frame " << i;
      for (int c = 0; c < kNumMuscles; ++c) {
        worst_alone =
            std::max(worst_alone, std::abs(double{decoded[i].motor[c]} - frames[i].motor[c]) *
                                      kPerceptualGainMm[c]);
      }
    }
    // The room is used: a per-control rule would stop every control far
    // below the bound to leave the shared vertex its share.
    EXPECT_GT(worst_alone, 0.2);
  }
}

TEST(MotorCodecTest, ASurfaceBudgetSpendsFewerBitsThanPerControlDeadZones) {
  MotorCodecConfig dead_zones;
  dead_zones.UsePerceptualSteps();
  MotorCodecConfig budget = dead_zones;
  budget.surface = ToyBudget(0.25, 0.1f);
  MotorEncoder a(dead_zones), b(budget);
  const auto frames = RandomPerformance(8, 600, 0.003);
  EncodeAll(a, frames);
  EncodeAll(b, frames);
  // The face's bits: head pose is coded alike in both.
  double face_a = 0, face_b = 0;
  for (int c = 0; c < kNumMuscles; ++c) {
    face_a += a.stats().control_bits[c];
    face_b += b.stats().control_bits[c];
  }
  std::printf("face bits: dead zones %.0f, budget %.0f\n", face_a, face_b);
  EXPECT_LT(face_b, face_a * 9 / 10);
  EXPECT_LT(b.stats().payload_bytes, a.stats().payload_bytes);
}

// The exact error (the benchmark's own measure) decides when the linear
// form is too kind: here it is 1.5 times the linear error.
TEST(MotorCodecTest, TheExactSurfaceErrorHasTheLastWord) {
  MotorCodecConfig config;
  config.UsePerceptualSteps();
  auto budget = ToyBudget(0.25, 0.1f);
  int64_t calls = 0;
  const SurfaceBudget& toy = *budget;
  budget->exact_error_mm = [&toy, &calls](const MotorVector& input, const MotorVector& decoded) {
    ++calls;
    return 1.5 * ToyError(toy, input, decoded);
  };
  config.surface = budget;
  MotorEncoder enc(config);
  const auto frames = RandomPerformance(12, 300, 0.01);
  const auto decoded = DecodeAll(EncodeAll(enc, frames));
  ASSERT_EQ(decoded.size(), frames.size());
  EXPECT_EQ(enc.stats().bound_misses, 0);
  EXPECT_GE(enc.stats().exact_checks, static_cast<int64_t>(frames.size())) << "every frame checked";
  EXPECT_EQ(calls, enc.stats().exact_checks);
  for (size_t i = 0; i < frames.size(); ++i) {
    EXPECT_LE(1.5 * ToyError(toy, frames[i].motor, decoded[i].motor), 0.25 + 1e-5) << "frame " << i;
  }
}

TEST(MotorCodecTest, ABrokenSurfaceBudgetIsNamed) {
  MotorCodecConfig c;
  auto b = ToyBudget(0.25);
  b->fields[kCorrugatorL].push_back({0, {1.f, 0.f, 0.f}});  // vertices must increase
  c.surface = b;
  EXPECT_NE(ValidateConfig(c).message().find("corrugator_l"), std::string::npos);
  b = ToyBudget(0.25);
  b->bound_mm = 0;
  c.surface = b;
  EXPECT_FALSE(ValidateConfig(c).ok());
  c.surface = ToyBudget(0.25);
  EXPECT_TRUE(ValidateConfig(c).ok());
}

TEST(MotorCodecTest, ThePerceptualFlagInAPBundleIsCorrupt) {
  MotorCodecConfig config;
  config.UsePerceptualSteps();
  MotorEncoder enc(config);
  const auto bundles = EncodeAll(enc, RandomPerformance(9, 60));
  ASSERT_GE(bundles.size(), 2u);
  MotorDecoder dec;
  ASSERT_TRUE(dec.Decode(bundles[0]).ok());
  EncodedBundle p = bundles[1];
  ASSERT_FALSE(p.starts_with_intra);
  p.payload[0] = static_cast<char>(p.payload[0] | 0x20);
  EXPECT_EQ(dec.Decode(p).status().code(), StatusCode::kCorrupt);
  EXPECT_TRUE(dec.Decode(bundles[1]).ok()) << "state untouched";
}

// Bits 6-7 of the flags byte carry the bitstream version: a bundle of
// version 2 (bits 0) or of a later one is refused as such, not misread.
TEST(MotorCodecTest, BundlesOfOtherBitstreamVersionsAreRefusedAsUnsupported) {
  MotorEncoder enc(MotorCodecConfig::LowBitrate());
  const auto bundles = EncodeAll(enc, RandomPerformance(3, 20));
  ASSERT_EQ(bundles[0].payload[0] & 0xC0, 0x80) << "version 4";
  for (int bits : {0x00, 0x40, 0xC0}) {
    MotorDecoder dec;
    EncodedBundle other = bundles[0];
    other.payload[0] = static_cast<char>((other.payload[0] & 0x3F) | bits);
    const Status status = dec.Decode(other).status();
    EXPECT_EQ(status.code(), StatusCode::kUnsupported);
    EXPECT_NE(status.message().find("version " + std::to_string(2 + (bits >> 6))),
              std::string::npos)
        << status.ToString();
    EXPECT_TRUE(dec.Decode(bundles[0]).ok()) << "state untouched";
  }
}

TEST(MotorCodecTest, DefaultStepIsAtMostOne128thOfEveryRange) {
  MotorCodecConfig config;
  for (int c = 0; c < kNumControls; ++c) EXPECT_GE(config.levels[c], 128);
}

TEST(MotorCodecTest, IntraFramesAreAtMostOnePeriodApart) {
  struct Case {
    int bundle, period;
  };
  for (Case k :
       {Case{10, 30}, Case{1, 30}, Case{7, 30}, Case{4, 5}, Case{30, 30}, Case{3, 3}, Case{1, 1}}) {
    MotorCodecConfig config;
    config.frames_per_bundle = k.bundle;
    config.intra_period_frames = k.period;
    MotorEncoder enc(config);
    const auto bundles = EncodeAll(enc, RandomPerformance(3, 200));
    ASSERT_FALSE(bundles.empty());
    EXPECT_TRUE(bundles.front().starts_with_intra);
    uint32_t last_intra = 0;
    for (const auto& b : bundles) {
      if (b.starts_with_intra) last_intra = b.first_frame;
      // Every frame of the bundle is within `period` frames of an intra frame.
      EXPECT_LT(b.first_frame + b.frame_count - 1 - last_intra, static_cast<uint32_t>(k.period))
          << "bundle " << k.bundle << " period " << k.period << " at " << b.first_frame;
    }
  }
}

TEST(MotorCodecTest, IntraPeriodOfThirtyFramesMeansOneIntraPerSecond) {
  MotorEncoder enc(MotorCodecConfig::LowBitrate());
  int intra = 0;
  for (const auto& b : EncodeAll(enc, RandomPerformance(4, 300))) intra += b.starts_with_intra;
  EXPECT_EQ(intra, 10);
}

TEST(MotorCodecTest, GapRefusesPFramesUntilTheNextIntraThenResyncs) {
  MotorEncoder enc(MotorCodecConfig::LowBitrate());
  const auto bundles = EncodeAll(enc, RandomPerformance(5, 120));
  ASSERT_EQ(bundles.size(), 12u);
  ASSERT_TRUE(bundles[3].starts_with_intra);
  MotorDecoder dec;
  ASSERT_TRUE(dec.Decode(bundles[0]).ok());
  // bundles[1] is lost.
  auto refused = dec.Decode(bundles[2]);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), StatusCode::kUnavailable);
  EXPECT_NE(refused.status().message().find("intra"), std::string::npos);
  EXPECT_TRUE(dec.waiting_for_intra());
  auto resynced = dec.Decode(bundles[3]);
  ASSERT_TRUE(resynced.ok()) << resynced.status().ToString();
  EXPECT_TRUE(resynced->intra);
  EXPECT_FALSE(dec.waiting_for_intra());
  // After resync the output is the encoder's reconstruction again.
  auto next = dec.Decode(bundles[4]);
  ASSERT_TRUE(next.ok());
  for (uint32_t k = 0; k < next->frames.size(); ++k) {
    EXPECT_TRUE(SameBits(next->frames[k].motor, enc.reconstruction()[40 + k].motor));
  }
}

TEST(MotorCodecTest, DecoderRefusesPFramesBeforeItsFirstIntra) {
  MotorEncoder enc(MotorCodecConfig::LowBitrate());
  const auto bundles = EncodeAll(enc, RandomPerformance(6, 40));
  MotorDecoder dec;
  auto out = dec.Decode(bundles[1]);
  ASSERT_FALSE(out.ok());
  EXPECT_EQ(out.status().code(), StatusCode::kUnavailable);
  EXPECT_TRUE(dec.Decode(bundles[0]).ok());
}

TEST(MotorCodecTest, DuplicateOrLateBundleIsIgnoredWithoutLosingSync) {
  MotorEncoder enc(MotorCodecConfig::LowBitrate());
  const auto bundles = EncodeAll(enc, RandomPerformance(7, 30));
  MotorDecoder dec;
  ASSERT_TRUE(dec.Decode(bundles[0]).ok());
  ASSERT_TRUE(dec.Decode(bundles[1]).ok());
  auto dup = dec.Decode(bundles[1]);
  ASSERT_FALSE(dup.ok());
  EXPECT_EQ(dup.status().code(), StatusCode::kInvalidArgument);
  auto late = dec.Decode(bundles[0]);
  EXPECT_FALSE(late.ok());
  EXPECT_FALSE(dec.waiting_for_intra());
  EXPECT_TRUE(dec.Decode(bundles[2]).ok());
}

TEST(MotorCodecTest, FrameNumberJumpInEncoderInputStartsAnIntraBundle) {
  MotorEncoder enc(MotorCodecConfig::LowBitrate());
  auto frames = RandomPerformance(8, 25);
  for (size_t i = 15; i < frames.size(); ++i) frames[i].frame_number += 100;  // 5 frames dropped
  const auto bundles = EncodeAll(enc, frames);
  ASSERT_EQ(bundles.size(), 3u);
  EXPECT_EQ(bundles[1].frame_count, 5u);  // ended early at the jump
  EXPECT_TRUE(bundles[2].starts_with_intra);
  EXPECT_EQ(bundles[2].first_frame, 115u);
  MotorDecoder dec;
  for (const auto& b : bundles) EXPECT_TRUE(dec.Decode(b).ok());
}

TEST(MotorCodecTest, ForceIntraMakesTheNextBundleIntra) {
  MotorEncoder enc(MotorCodecConfig::LowBitrate());
  const auto frames = RandomPerformance(9, 20);
  std::vector<EncodedBundle> bundles;
  for (int i = 0; i < 10; ++i)
    for (auto& b : enc.Push(frames[i])) bundles.push_back(b);
  enc.ForceIntra();
  for (int i = 10; i < 20; ++i)
    for (auto& b : enc.Push(frames[i])) bundles.push_back(b);
  ASSERT_EQ(bundles.size(), 2u);
  EXPECT_TRUE(bundles[1].starts_with_intra);
}

TEST(MotorCodecTest, StillControlsCostAlmostNothing) {
  MotorEncoder enc(MotorCodecConfig::LowBitrate());
  std::vector<MotorFrame> frames;
  for (int i = 0; i < 300; ++i) {
    MotorFrame f;
    f.frame_number = static_cast<uint32_t>(i);
    f.capture_time_us = kStart + i * Micros{kInterval};
    f.motor[kZygomaticMajorL] = f.motor[kZygomaticMajorR] = 0.6f;  // a held smile
    frames.push_back(f);
  }
  size_t p_bytes = 0, p_bundles = 0;
  for (const auto& b : EncodeAll(enc, frames)) {
    if (!b.starts_with_intra) {
      p_bytes += b.payload.size();
      ++p_bundles;
    }
  }
  ASSERT_EQ(p_bundles, 20u);
  // One byte for ten still frames: a P bundle has no flags byte.
  EXPECT_EQ(p_bytes, p_bundles);
}

TEST(MotorCodecTest, CaptureTimeJitterIsCodedToTheMillisecond) {
  MotorEncoder enc(MotorCodecConfig::LowBitrate());
  auto frames = RandomPerformance(10, 50);
  std::mt19937_64 rng(10);
  for (auto& f : frames) f.capture_time_us += static_cast<Micros>(rng() % 6001) - 3000;
  std::sort(frames.begin(), frames.end(), [](const MotorFrame& a, const MotorFrame& b) {
    return a.frame_number < b.frame_number;
  });
  const auto bundles = EncodeAll(enc, frames);
  MotorDecoder dec;
  size_t i = 0;
  for (const auto& b : bundles) {
    EXPECT_EQ(b.capture_time_us, frames[i].capture_time_us);
    if (b.starts_with_intra) EXPECT_NE(b.payload[0] & 2, 0) << "time deviations flagged";
    auto out = dec.Decode(b);
    ASSERT_TRUE(out.ok());
    for (const auto& f : out->frames) {
      EXPECT_LE(std::abs(f.capture_time_us - frames[i].capture_time_us), kTimeQuantumUs / 2);
      EXPECT_EQ(f.capture_time_us, enc.reconstruction()[i].capture_time_us);
      ++i;
    }
  }
}

// Frames on the nominal clock: an intra bundle's flags say so, and a P
// bundle's one coded bit that does costs little once its model has learnt.
TEST(MotorCodecTest, NominalFrameTimesCostAlmostNoTimeBits) {
  MotorCodecConfig config = MotorCodecConfig::LowBitrate();
  config.intra_period_frames = 250;
  MotorEncoder enc(config);
  int p_bundles = 0;
  for (const auto& b : EncodeAll(enc, RandomPerformance(11, 250))) {
    if (b.starts_with_intra) {
      EXPECT_EQ(b.payload[0] & 2, 0);
    } else {
      ++p_bundles;
    }
  }
  ASSERT_EQ(p_bundles, 24);
  std::printf("time bits: %.2f over %d P bundles\n", enc.stats().time_bits, p_bundles);
  EXPECT_LT(enc.stats().time_bits, 0.25 * p_bundles);
}

// A sender that runs off its nominal clock (a recording made faster than
// real time: frames 1-15 ms apart instead of 33) keeps every frame's time
// to half a millisecond, and pays for the spread of its intervals, not for how
// far each frame is from the nominal clock.
TEST(MotorCodecTest, TimesOffTheNominalClockCostTheirJitterNotTheirDrift) {
  std::mt19937_64 rng(4);
  std::uniform_int_distribution<int> interval_ms(1, 15);
  auto frames = RandomPerformance(6, 600);
  Micros t = kStart;
  for (auto& f : frames) {
    f.capture_time_us = t;
    t += interval_ms(rng) * 1000;
  }
  MotorCodecConfig config = MotorCodecConfig::LowBitrate();
  config.intra_period_frames = kStreamIntraPeriodFrames;  // as the senders
  MotorEncoder enc(config);
  const auto decoded = DecodeAll(EncodeAll(enc, frames));
  ASSERT_EQ(decoded.size(), frames.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    EXPECT_LE(std::abs(decoded[i].capture_time_us - frames[i].capture_time_us), kTimeQuantumUs / 2)
        << "frame " << i;
  }
  // Uniform over 15 values is 3.9 bits; coding each frame's distance from
  // the nominal clock instead (bitstream 2), which grows to 300 ms within a
  // bundle, costs about twice that.
  EXPECT_LT(enc.stats().time_bits / static_cast<double>(frames.size()), 4.5);
}

TEST(MotorCodecTest, CustomFinerQuantiserTravelsWithIntraFrames) {
  MotorCodecConfig config;
  config.levels.fill(1024);
  config.levels[kJawOpen] = 4096;
  MotorEncoder enc(config);
  const auto frames = RandomPerformance(12, 100);
  MotorDecoder dec;
  size_t i = 0;
  for (const auto& b : EncodeAll(enc, frames)) {
    auto out = dec.Decode(b);
    ASSERT_TRUE(out.ok()) << out.status().ToString();
    for (const auto& f : out->frames) {
      EXPECT_LE(std::abs(f.motor[kJawOpen] - frames[i].motor[kJawOpen]), 1.0 / 8192 + 1e-7);
      EXPECT_TRUE(SameBits(f.motor, enc.reconstruction()[i].motor));
      ++i;
    }
  }
}

TEST(MotorCodecTest, BundlesThatWouldExceedThePayloadLimitAreSplit) {
  MotorCodecConfig config;
  config.levels.fill(kMaxLevels);
  config.frames_per_bundle = 30;
  MotorEncoder enc(config);
  std::mt19937_64 rng(13);
  std::vector<MotorFrame> frames;
  for (int i = 0; i < 90; ++i) {
    MotorFrame f;
    f.frame_number = static_cast<uint32_t>(i);
    f.capture_time_us = kStart + i * Micros{kInterval};
    for (int c = 0; c < kNumControls; ++c) {
      f.motor[c] =
          Info(c).min + (Info(c).max - Info(c).min) * static_cast<float>(rng() % 1000) / 999;
    }
    frames.push_back(f);
  }
  const auto bundles = EncodeAll(enc, frames);
  EXPECT_GT(bundles.size(), 3u);
  MotorDecoder dec;
  uint32_t total = 0;
  for (const auto& b : bundles) {
    EXPECT_LE(b.payload.size(), kMaxBundlePayloadBytes);
    ASSERT_TRUE(dec.Decode(b).ok());
    total += b.frame_count;
  }
  EXPECT_EQ(total, 90u);
}

TEST(MotorCodecTest, NonFiniteAndOutOfRangeInputIsClampedNotPropagated) {
  MotorEncoder enc(MotorCodecConfig::LowLatency());
  MotorFrame f;
  f.motor[kJawOpen] = std::nanf("");
  f.motor[kHeadTx] = 7.0f;
  f.motor[kHeadRoll] = -std::numeric_limits<float>::infinity();
  auto bundles = enc.Push(f);
  ASSERT_EQ(bundles.size(), 1u);
  MotorDecoder dec;
  auto out = dec.Decode(bundles[0]);
  ASSERT_TRUE(out.ok());
  EXPECT_TRUE(IsInRange(out->frames[0].motor));
  EXPECT_EQ(out->frames[0].motor[kHeadTx], Info(kHeadTx).max);
}

TEST(MotorCodecTest, InvalidConfigurationsAreNamed) {
  MotorCodecConfig c;
  c.frames_per_bundle = 0;
  EXPECT_NE(ValidateConfig(c).message().find("frames per bundle"), std::string::npos);
  c = MotorCodecConfig();
  c.levels[kDepressorAnguliOrisR] = 8;
  EXPECT_NE(ValidateConfig(c).message().find("depressor_anguli_oris_r"), std::string::npos);
  c = MotorCodecConfig();
  c.intra_period_frames = 0;
  EXPECT_FALSE(ValidateConfig(c).ok());
  // Intra frames start bundles, so a bundle cannot be longer than the period.
  c = MotorCodecConfig();
  c.intra_period_frames = 5;
  c.frames_per_bundle = 6;
  EXPECT_NE(ValidateConfig(c).message().find("intra period"), std::string::npos);
  EXPECT_TRUE(ValidateConfig(MotorCodecConfig()).ok());
}

// ---- hostile input ---------------------------------------------------------

std::vector<EncodedBundle> RealBundles() {
  MotorEncoder enc(MotorCodecConfig::LowBitrate());
  return EncodeAll(enc, RandomPerformance(14, 60));
}

TEST(MotorCodecTest, EveryTruncationOfARealBundleIsRejectedAndLeavesStateIntact) {
  const auto bundles = RealBundles();
  for (size_t which : {size_t{0}, size_t{1}}) {
    const EncodedBundle& good = bundles[which];
    for (size_t len = 0; len < good.payload.size(); ++len) {
      MotorDecoder dec;
      if (which == 1) {
        ASSERT_TRUE(dec.Decode(bundles[0]).ok());
      }
      EncodedBundle cut = good;
      cut.payload.resize(len);
      auto out = dec.Decode(cut);
      if (out.ok()) {
        // A prefix can only be accepted if it decodes to valid, in-range frames.
        for (const auto& f : out->frames) EXPECT_TRUE(IsInRange(f.motor));
        continue;
      }
      // The failed bundle did not disturb the decoder: the real one decodes.
      auto again = dec.Decode(good);
      EXPECT_TRUE(again.ok()) << "after truncation to " << len << ": " << again.status().ToString();
    }
  }
}

TEST(MotorCodecTest, TrailingBytesAreRejected) {
  auto b = RealBundles()[0];
  b.payload += std::string(6, '\x33');
  MotorDecoder dec;
  auto out = dec.Decode(b);
  ASSERT_FALSE(out.ok());
  EXPECT_EQ(out.status().code(), StatusCode::kCorrupt);
}

TEST(MotorCodecTest, GarbageNeverCrashesAndNeverYieldsOutOfRangeValues) {
  std::mt19937_64 rng(15);
  const auto real = RealBundles();
  int accepted = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    MotorDecoder dec;
    EncodedBundle b;
    if (trial % 2 == 0) {
      b = real[0];  // flip bytes of a real bundle
      for (int k = 0; k < 1 + trial % 4; ++k) {
        b.payload[rng() % b.payload.size()] ^= static_cast<char>(1 + rng() % 255);
      }
    } else {
      b.payload.resize(rng() % 80);
      for (auto& ch : b.payload) ch = static_cast<char>(rng());
      // Often a plausible flags byte (intra, maybe times) so the body is parsed.
      if (!b.payload.empty() && trial % 3 == 0)
        b.payload[0] = static_cast<char>(1 + 2 * ((trial / 3) % 2));
    }
    b.frame_count = 1 + static_cast<uint32_t>(rng() % kMaxFramesPerBundle);
    b.frame_interval_us = kInterval;
    auto out = dec.Decode(b);
    if (out.ok()) {
      ++accepted;
      ASSERT_EQ(out->frames.size(), b.frame_count);
      for (const auto& f : out->frames) ASSERT_TRUE(IsInRange(f.motor));
    }
  }
  // Most garbage fails validation; what passes is harmless (checked above).
  EXPECT_LT(accepted, 20000 / 2);
}

TEST(MotorCodecTest, OversizedOrMiscountedBundlesAreRejectedBeforeDecoding) {
  auto b = RealBundles()[0];
  MotorDecoder dec;
  EncodedBundle big = b;
  big.payload.resize(kMaxBundlePayloadBytes + 1, '\0');
  EXPECT_EQ(dec.Decode(big).status().code(), StatusCode::kCorrupt);
  EncodedBundle zero = b;
  zero.frame_count = 0;
  EXPECT_EQ(dec.Decode(zero).status().code(), StatusCode::kCorrupt);
  EncodedBundle many = b;
  many.frame_count = kMaxFramesPerBundle + 1;
  EXPECT_EQ(dec.Decode(many).status().code(), StatusCode::kCorrupt);
  EncodedBundle interval = b;
  interval.frame_interval_us = 0;
  EXPECT_EQ(dec.Decode(interval).status().code(), StatusCode::kCorrupt);
  EncodedBundle later_version = b;
  later_version.payload[0] = static_cast<char>(later_version.payload[0] | 0xC0);
  EXPECT_EQ(dec.Decode(later_version).status().code(), StatusCode::kUnsupported);
  EncodedBundle bad_predictor = b;
  bad_predictor.payload[0] = static_cast<char>(bad_predictor.payload[0] | 0x18);
  EXPECT_EQ(dec.Decode(bad_predictor).status().code(), StatusCode::kCorrupt);
  EncodedBundle table_in_p = b;
  table_in_p.payload[0] = static_cast<char>(0x84);  // version 4, a table, not intra
  EXPECT_EQ(dec.Decode(table_in_p).status().code(), StatusCode::kCorrupt);
  EXPECT_TRUE(dec.Decode(b).ok());
}

}  // namespace
}  // namespace mimic
