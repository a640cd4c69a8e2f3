#include "sender/bitrate/bitrate_report.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "sender/bitrate/scripted_performance.h"

namespace mimic {
namespace {

MotorRecording TenSeconds() {
  PerformanceOptions o;
  o.duration_s = 10;
  return GeneratePerformance(o);
}

TEST(BitrateReportTest, WireRatesAddRealFramingAndPerPacketHeaders) {
  auto r = MeasureBitrate(TenSeconds(), MotorCodecConfig::LowBitrate());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->frames, 300);
  EXPECT_EQ(r->bundles, 30);
  EXPECT_DOUBLE_EQ(r->packets_per_s, 3.0);
  // IPv6 headers are 20 bytes longer than IPv4's, per packet.
  EXPECT_NEAR(r->wire_kbps_ipv6 - r->wire_kbps_ipv4, 3.0 * 20 * 8 / 1000, 1e-9);
  // A compact FramePacket (wire v5) adds at least its kind byte and session
  // id (9 bytes) and headers to the payload.
  EXPECT_GT(r->wire_kbps_ipv4, r->payload_kbps + 3.0 * (28 + 9) * 8 / 1000);
  // Sealed, the session id is left out (the receiver knows it) and the
  // 16-byte tag, the kind byte inside and a one-byte sequence (30
  // packets) come in: 10 bytes a packet more.
  EXPECT_NEAR(r->sealed_wire_kbps_ipv4, r->wire_kbps_ipv4 + 3.0 * (16 + 1 + 1 - 8) * 8 / 1000,
              1e-9);
  EXPECT_TRUE(r->bit_exact);
  EXPECT_LE(r->max_abs_error, 1.0 / 256);
  EXPECT_GT(r->rms_error, 0);
  EXPECT_EQ(r->intra_frames, 10);
  EXPECT_GT(r->intra_bit_share, 0);
  EXPECT_LT(r->intra_bit_share, 1);
  EXPECT_EQ(r->window_time_s.size(), 10u);
}

TEST(BitrateReportTest, FramingPartsAccountForEveryWireByteBesidesThePayload) {
  auto r = MeasureBitrate(TenSeconds(), MotorCodecConfig::LowBitrate());
  ASSERT_TRUE(r.ok());
  double framing = 0;
  for (double b : r->framing_bytes_per_packet) framing += b;
  EXPECT_NEAR(r->wire_kbps_ipv4, r->payload_kbps + r->packets_per_s * (28 + framing) * 8 / 1000,
              1e-9);
  EXPECT_DOUBLE_EQ(r->framing_bytes_per_packet[0], 1.0);  // the kind byte
  EXPECT_DOUBLE_EQ(r->framing_bytes_per_packet[1], 8.0);  // the session id
  EXPECT_DOUBLE_EQ(r->framing_bytes_per_packet[2], 2.0);  // 16-bit milliseconds
  // The frame number's varint: frames 0-127 in one byte, up to 299 in two.
  EXPECT_NEAR(r->framing_bytes_per_packet[3], (13 + 2.0 * 17) / 30, 1e-9);
  EXPECT_DOUBLE_EQ(r->framing_bytes_per_packet[4], 1.0);  // count, intra and interval flags
  // At the recording's nominal rate the interval is left out (wire v2).
  EXPECT_DOUBLE_EQ(r->framing_bytes_per_packet[5], 0.0);
  EXPECT_NEAR(r->sealed_wire_kbps_ipv4 - r->wire_kbps_ipv4,
              r->packets_per_s * r->sealing_bytes_per_packet * 8 / 1000, 1e-9);
}

TEST(BitrateReportTest, LatencyModeSendsAPacketPerFrame) {
  auto r = MeasureBitrate(TenSeconds(), MotorCodecConfig::LowLatency());
  ASSERT_TRUE(r.ok());
  EXPECT_DOUBLE_EQ(r->packets_per_s, 30.0);
  auto bundled = MeasureBitrate(TenSeconds(), MotorCodecConfig::LowBitrate());
  ASSERT_TRUE(bundled.ok());
  EXPECT_GT(r->wire_kbps_ipv4, 3 * bundled->wire_kbps_ipv4);
}

TEST(BitrateReportTest, AlternativesIncludeRawAndRangeCodedRows) {
  const auto rows = MeasureAlternatives(TenSeconds(), MotorCodecConfig::LowBitrate());
  ASSERT_GE(rows.size(), 8u);
  EXPECT_NEAR(rows[0].bits_per_frame, 30 * 8, 1e-9);  // 129 levels need 8 bits
  double best = 1e9;
  for (const auto& row : rows) best = std::min(best, row.bits_per_frame);
  auto ours = MeasureBitrate(TenSeconds(), MotorCodecConfig::LowBitrate());
  ASSERT_TRUE(ours.ok());
  EXPECT_NEAR(best, ours->bits_per_frame, 1e-9) << "the default is the best row";
}

}  // namespace
}  // namespace mimic

namespace mimic {
namespace {

TEST(BitrateReportTest, JitterFloorGrowsWithSigmaAndIsZeroWithoutJitter) {
  PerformanceOptions clean;
  clean.jitter_sigma = 0;
  const auto rec = GeneratePerformance(clean);
  const MotorCodecConfig config;
  EXPECT_EQ(JitterEntropyFloorKbps(rec, 0, config), 0);
  const double small = JitterEntropyFloorKbps(rec, 0.002, config);
  const double spec = JitterEntropyFloorKbps(rec, 0.01, config);
  EXPECT_GT(small, 0);
  EXPECT_GT(spec, small);
  // White jitter of sigma 0.01 on all 30 controls at 1/128 steps carries
  // more than 1 kbit/s by itself: no codec meeting the error bound can code
  // the benchmark trajectory in less.
  EXPECT_GT(spec, 1.0);
}

TEST(BitrateReportTest, CodecStaysAboveTheJitterFloor) {
  PerformanceOptions o;
  o.duration_s = 20;
  PerformanceOptions clean = o;
  clean.jitter_sigma = 0;
  auto r = MeasureBitrate(GeneratePerformance(o), MotorCodecConfig::LowBitrate());
  ASSERT_TRUE(r.ok());
  EXPECT_GT(r->payload_kbps, JitterEntropyFloorKbps(GeneratePerformance(clean), 0.01, {}));
}

}  // namespace
}  // namespace mimic

namespace mimic {
namespace {

// Without tracker jitter the same scripted performance fits the issue's
// 1 kbit/s payload: what is left above it on the committed trajectory is
// the jitter's own entropy.
TEST(BitrateReportTest, JitterFreePerformanceFitsInOneKilobitPerSecond) {
  PerformanceOptions clean;
  clean.jitter_sigma = 0;
  auto r = MeasureBitrate(GeneratePerformance(clean), MotorCodecConfig::LowBitrate());
  ASSERT_TRUE(r.ok());
  EXPECT_LE(r->payload_kbps, 1.0);
  EXPECT_LE(r->max_abs_error, 1.0 / 256);
  EXPECT_TRUE(r->bit_exact);
}

// A head-pose control that drifts one level a frame moves every frame on
// the codec's levels (it has no dead zone), where the unconstrained floor
// holds it within 1/256 of its range around any value, for two frames or
// one (the spread reaches the width exactly, rounded either way); a
// jaw alternating between two neighbouring levels costs no move in either.
TEST(BitrateReportTest, TheFloorOnTheCodecsLevelsMovesPoseAtEveryLevelChange) {
  const auto levels = MotorCodecConfig().UsePerceptualSteps().levels;
  MotorRecording r;
  r.frame_rate_millihz = 25000;
  for (int i = 0; i < 100; ++i) {
    MotorFrame f;
    f.frame_number = static_cast<uint32_t>(i);
    f.capture_time_us = i * 40'000;
    f.motor[kHeadYaw] = DequantizeControl(kHeadYaw, 20 + i, levels[kHeadYaw]);
    f.motor[kJawOpen] = DequantizeControl(kJawOpen, 50 + i % 2, levels[kJawOpen]);
    r.frames.push_back(f);
  }
  EXPECT_NEAR(LevelHoldFloorMovesPerFrame(r, 0.25, levels), 0.99, 1e-9);
  EXPECT_LT(HoldFloorMovesPerFrame(r, 0.25), 0.75);
}

MotorRecording JawTrack(const std::vector<double>& steps) {
  const auto levels = MotorCodecConfig().UsePerceptualSteps().levels;
  MotorRecording r;
  r.frame_rate_millihz = 25000;
  for (size_t i = 0; i < steps.size(); ++i) {
    MotorFrame f;
    f.frame_number = static_cast<uint32_t>(i);
    f.capture_time_us = static_cast<int64_t>(i) * 40'000;
    f.motor[kJawOpen] = static_cast<float>(steps[i] / levels[kJawOpen]);
    r.frames.push_back(f);
  }
  return r;
}

// The jaw ramps 0.3 of its step a frame for 100 frames (30 steps), then
// holds: holding it piecewise constant within its 0.25 mm (one step) takes
// a move every 7 frames or so; a line or a ramp between two moves serves
// the whole ramp, and ramps drawn within 10-frame bundles take at most one
// move a bundle, on the codec's levels too.
TEST(BitrateReportTest, ASlowRampCostsTheRampFloorsFewerMovesThanItsLevelCrossings) {
  std::vector<double> steps;
  for (int i = 0; i < 200; ++i) steps.push_back(50 + 0.3 * std::min(i, 99));
  const MotorRecording r = JawTrack(steps);
  const auto levels = MotorCodecConfig().UsePerceptualSteps().levels;
  const double n = 200;
  EXPECT_GE(HoldFloorMovesPerFrame(r, 0.25) * n, 12);
  EXPECT_GE(LevelHoldFloorMovesPerFrame(r, 0.25, levels) * n, 12);
  EXPECT_LE(LinearHoldFloorMovesPerFrame(r, 0.25) * n, 1 + 1e-9);
  EXPECT_LE(RampHoldFloorMovesPerFrame(r, 0.25, 0) * n, 1 + 1e-9);
  EXPECT_LE(RampHoldFloorMovesPerFrame(r, 0.25, 10) * n, 10 + 1e-9);
  EXPECT_LE(RampHoldFloorMovesPerFrame(r, 0.25, 10, &levels) * n, 10 + 1e-9);
}

// A step is one move on every floor: the ramp floors hold and step as the
// hold floors do.
TEST(BitrateReportTest, AStepIsOneMoveOnEveryFloor) {
  std::vector<double> steps(100, 50);
  for (int i = 50; i < 100; ++i) steps[i] = 70;
  const MotorRecording r = JawTrack(steps);
  const auto levels = MotorCodecConfig().UsePerceptualSteps().levels;
  EXPECT_NEAR(HoldFloorMovesPerFrame(r, 0.25) * 100, 1, 1e-9);
  EXPECT_NEAR(LevelHoldFloorMovesPerFrame(r, 0.25, levels) * 100, 1, 1e-9);
  EXPECT_NEAR(LinearHoldFloorMovesPerFrame(r, 0.25) * 100, 1, 1e-9);
  EXPECT_NEAR(RampHoldFloorMovesPerFrame(r, 0.25, 0) * 100, 1, 1e-9);
  EXPECT_NEAR(RampHoldFloorMovesPerFrame(r, 0.25, 10, &levels) * 100, 1, 1e-9);
}

// The causal model on the same slow ramp: holding crosses a level every
// few frames; continuing ramps takes a few moves to find the slope and then
// follows it with zero residuals until the ramp ends.
TEST(BitrateReportTest, TheRampModelFollowsASlowRampWithFewerMovesThanHolding) {
  std::vector<double> steps;
  for (int i = 0; i < 200; ++i) steps.push_back(50 + 0.3 * std::min(i, 99));
  const auto levels = MotorCodecConfig().UsePerceptualSteps().levels;
  const RampModelMoves m = ModelRampPredictor(JawTrack(steps), 0.25, levels, 9);
  EXPECT_GE(m.hold_moves_per_frame * 200, 14);
  EXPECT_LE(m.ramp_moves_per_frame * 200, 4);
  EXPECT_GT(m.ramp_flag_bits_per_move, 0);
}

}  // namespace
}  // namespace mimic
