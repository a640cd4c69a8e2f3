#include "sender/bitrate/smoothing_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace mimic {
namespace {

constexpr Micros kFrameUs = 40'000;

// 20 s at 25 fps: the jaw opens and closes every 2 s with jitter between,
// the lids blink; other controls still with jitter.
MotorRecording Clip() {
  MotorRecording r;
  r.frame_rate_millihz = 25000;
  std::mt19937 rng(5);
  std::normal_distribution<float> noise(0.f, 0.005f);
  for (int n = 0; n < 500; ++n) {
    MotorFrame f;
    f.frame_number = static_cast<uint32_t>(n);
    f.capture_time_us = 1'000'000 + n * kFrameUs;
    f.motor = NeutralMotorVector();
    for (int c = 0; c < kNumMuscles; ++c) f.motor[c] = 0.2f + noise(rng);
    f.motor[kJawOpen] = (n / 25) % 2 ? 0.7f : 0.2f;
    f.motor[kUpperEyelidL] = f.motor[kUpperEyelidR] = n % 60 < 4 ? 0.9f : 0.1f;
    f.motor = ClampToRange(f.motor);
    r.frames.push_back(f);
  }
  return r;
}

TEST(SmoothingReportTest, NoFilterIsARatioOfOneAndNoLag) {
  const MotorRecording raw = Clip();
  const SmoothingReport r = MeasureSmoothing(raw, SmoothRecording(raw, {FilterKind::kOneEuro, 0}));
  EXPECT_GT(r.still_samples, 5000);
  EXPECT_DOUBLE_EQ(r.still_jitter_ratio, 1.0);
  EXPECT_NEAR(r.added_lag_ms, 0.0, 1e-9);
}

TEST(SmoothingReportTest, ASignalOneFrameLateHasOneFrameOfLag) {
  const MotorRecording raw = Clip();
  MotorRecording late = raw;
  for (size_t i = late.frames.size() - 1; i > 0; --i) late.frames[i].motor = raw.frames[i - 1].motor;
  const SmoothingReport r = MeasureSmoothing(raw, late);
  EXPECT_NEAR(r.jaw_lag_ms, 40.0, 4.0);
  EXPECT_NEAR(r.lid_left_lag_ms, 40.0, 4.0);
  EXPECT_NEAR(r.added_lag_ms, 40.0, 4.0);
  EXPECT_NEAR(r.lag_ms[kFrontalisInnerL], 40.0, 4.0);
  EXPECT_EQ(r.lag_ms[kHeadYaw], 0.0) << "still all along";
}

TEST(SmoothingReportTest, TheDefaultFilterCalmsStillStretchesAndKeepsTheSteps) {
  const MotorRecording raw = Clip();
  const SmoothingReport r =
      MeasureSmoothing(raw, SmoothRecording(raw, {FilterKind::kOneEuro, kDefaultSmoothing}));
  EXPECT_LT(r.still_jitter_ratio, 0.8);
  EXPECT_LT(r.added_lag_ms, 20.0);
}

}  // namespace
}  // namespace mimic
