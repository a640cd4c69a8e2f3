// The codec on the benchmark recordings (tests/data/{franck,cap12,cap13}),
// smoothed as mimic-send smooths them and coded as it codes them (the
// perceptual steps and the face model's surface budget): the decoder
// reproduces the encoder bit for bit, every frame stays within the
// perceptual bound on the face model's surface, and damaged bundles of a
// real stream are refused without disturbing the decoder.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "common/codec/motor_codec.h"
#include "common/codec/motor_recording.h"
#include "sender/bitrate/smoothing_report.h"
#include "sender/bitrate/surface_budget.h"
#include "sender/bitrate/surface_error.h"
#include "sender/map/activation_filter.h"

namespace mimic {
namespace {

constexpr double kBoundMm = 0.25;

MotorRecording Smoothed(const std::string& name) {
  const char* root = std::getenv("MIMIC_SOURCE_DIR");
  const std::string path = std::string(root ? root : ".") + "/tests/data/" + name + ".mimicrec";
  auto raw = ReadMotorRecording(path);
  EXPECT_TRUE(raw.ok()) << path << ": " << raw.status().ToString();
  if (!raw.ok()) return {};
  ActivationFilterOptions filter;
  filter.strength = kDefaultSmoothing;
  return SmoothRecording(*raw, filter);
}

MotorCodecConfig SenderConfig(const MotorRecording& r, int frames_per_bundle) {
  MotorCodecConfig config;
  config.frames_per_bundle = frames_per_bundle;
  config.intra_period_frames = kStreamIntraPeriodFrames;
  config.frame_interval_us = static_cast<uint32_t>(1e9 / r.frame_rate_millihz);
  config.UsePerceptualSteps();
  config.surface = MakeSurfaceBudget(kBoundMm);
  return config;
}

std::vector<EncodedBundle> Encode(MotorEncoder& encoder, const MotorRecording& r) {
  std::vector<EncodedBundle> bundles;
  for (const MotorFrame& f : r.frames) {
    for (auto& b : encoder.Push(f)) bundles.push_back(std::move(b));
  }
  if (auto b = encoder.Flush()) bundles.push_back(std::move(*b));
  return bundles;
}

TEST(RecordingCodecTest, TheBenchmarkRecordingsDecodeBitExactlyWithinTheSurfaceBound) {
  SurfaceErrorMeter meter;
  for (const char* name : {"franck", "cap12", "cap13"}) {
    const MotorRecording r = Smoothed(name);
    ASSERT_FALSE(r.frames.empty()) << name;
    MotorEncoder encoder(SenderConfig(r, 10));
    const auto bundles = Encode(encoder, r);
    MotorDecoder decoder;
    std::vector<MotorFrame> decoded;
    for (const auto& b : bundles) {
      auto out = decoder.Decode(b);
      ASSERT_TRUE(out.ok()) << name << " frame " << b.first_frame << ": "
                            << out.status().ToString();
      decoded.insert(decoded.end(), out->frames.begin(), out->frames.end());
    }
    ASSERT_EQ(decoded.size(), r.frames.size()) << name;
    EXPECT_EQ(encoder.stats().bound_misses, 0) << name;
    double worst = 0, worst_lid = 0;
    for (size_t i = 0; i < decoded.size(); ++i) {
      const MotorFrame& mine = encoder.reconstruction()[i];
      ASSERT_EQ(
          std::memcmp(decoded[i].motor.data(), mine.motor.data(), sizeof(float) * kNumControls), 0)
          << name << " frame " << i;
      EXPECT_EQ(decoded[i].capture_time_us, mine.capture_time_us) << name << " frame " << i;
      const SurfaceError e = meter.Measure(r.frames[i].motor, decoded[i].motor);
      worst = std::max(worst, e.vertex_mm);
      worst_lid = std::max(worst_lid, e.lid_mm);
    }
    EXPECT_LE(worst, kBoundMm) << name;
    EXPECT_LE(worst_lid, kBoundMm) << name;
    // Head pose, off the face model, keeps its own bound: half a step.
    for (size_t i = 0; i < decoded.size(); ++i) {
      for (int c = kNumMuscles; c < kNumControls; ++c) {
        const double range = double{Info(c).max} - Info(c).min;
        EXPECT_LE(std::abs(double{decoded[i].motor[c]} - r.frames[i].motor[c]),
                  range / kPerceptualLevels[c] / 2 * (1 + 1e-6))
            << name << " " << Info(c).name << " frame " << i;
      }
    }
  }
}

// One frame a packet (the low-latency mode) has no frames ahead to place
// moved controls by; the bound and bit-exactness hold all the same.
TEST(RecordingCodecTest, OneFrameAPacketStaysBitExactWithinTheSurfaceBound) {
  const MotorRecording r = Smoothed("cap13");
  ASSERT_FALSE(r.frames.empty());
  MotorEncoder encoder(SenderConfig(r, 1));
  const auto bundles = Encode(encoder, r);
  ASSERT_EQ(bundles.size(), r.frames.size());
  MotorDecoder decoder;
  SurfaceErrorMeter meter;
  for (size_t i = 0; i < bundles.size(); ++i) {
    auto out = decoder.Decode(bundles[i]);
    ASSERT_TRUE(out.ok()) << out.status().ToString();
    ASSERT_EQ(std::memcmp(out->frames[0].motor.data(), encoder.reconstruction()[i].motor.data(),
                          sizeof(float) * kNumControls),
              0)
        << "frame " << i;
    EXPECT_LE(meter.Measure(r.frames[i].motor, out->frames[0].motor).vertex_mm, kBoundMm)
        << "frame " << i;
  }
}

// Every truncation of a real stream's bundles and every flipped byte is
// refused, or decodes to in-range values, and a refused bundle leaves the
// decoder as it was: the real bundle decodes after it.
TEST(RecordingCodecTest, DamagedBundlesOfARealStreamAreRefusedAndLeaveTheDecoderIntact) {
  const MotorRecording r = Smoothed("cap13");
  ASSERT_FALSE(r.frames.empty());
  MotorEncoder encoder(SenderConfig(r, 10));
  const auto bundles = Encode(encoder, r);
  ASSERT_GT(bundles.size(), 40u);
  ASSERT_TRUE(bundles[0].starts_with_intra);
  int refused = 0, tried = 0;
  for (size_t which : {size_t{0}, size_t{7}, size_t{30}}) {
    const EncodedBundle& good = bundles[which];
    auto check = [&](const EncodedBundle& bad, const std::string& what) {
      MotorDecoder dec;  // in the state just before `good`
      for (size_t k = 0; k < which; ++k) ASSERT_TRUE(dec.Decode(bundles[k]).ok());
      ++tried;
      auto out = dec.Decode(bad);
      if (out.ok()) {
        for (const auto& f : out->frames) EXPECT_TRUE(IsInRange(f.motor)) << what;
        return;
      }
      ++refused;
      auto again = dec.Decode(good);
      EXPECT_TRUE(again.ok()) << what << ": " << again.status().ToString();
    };
    for (size_t len = 0; len < good.payload.size(); ++len) {
      EncodedBundle cut = good;
      cut.payload.resize(len);
      check(cut, "bundle " + std::to_string(which) + " cut to " + std::to_string(len));
    }
    for (size_t pos = 0; pos < good.payload.size(); ++pos) {
      for (int bit : {0x01, 0x80}) {
        EncodedBundle flipped = good;
        flipped.payload[pos] = static_cast<char>(flipped.payload[pos] ^ bit);
        check(flipped, "bundle " + std::to_string(which) + " byte " + std::to_string(pos));
      }
    }
  }
  // What decodes is harmless; most damage is caught.
  EXPECT_GT(refused, tried / 2);
}

}  // namespace
}  // namespace mimic
