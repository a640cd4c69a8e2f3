#include "sender/bitrate/scripted_performance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "common/base/file.h"

namespace mimic {
namespace {

PerformanceOptions Clean() {
  PerformanceOptions o;
  o.jitter_sigma = 0;
  return o;
}

TEST(ScriptedPerformanceTest, SameSeedGivesTheSameTrajectoryAndOtherSeedsDiffer) {
  const std::string a = SerializeMotorRecording(GeneratePerformance({}));
  EXPECT_EQ(a, SerializeMotorRecording(GeneratePerformance({})));
  PerformanceOptions other;
  other.seed = 2;
  EXPECT_NE(a, SerializeMotorRecording(GeneratePerformance(other)));
}

TEST(ScriptedPerformanceTest, TheCommittedTrajectoryIsThisGeneratorsDefaultOutput) {
  const char* src = std::getenv("MIMIC_SOURCE_DIR");
  auto bytes = ReadFile(std::string(src ? src : ".") + "/tests/data/performance_60s.mimicrec");
  ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
  EXPECT_TRUE(*bytes == SerializeMotorRecording(GeneratePerformance({})))
      << "regenerate with: mimic-bitrate --synthetic --save-recording "
         "tests/data/performance_60s.mimicrec";
}

TEST(ScriptedPerformanceTest, IsSixtySecondsAtThirtyFpsOnTheNominalClock) {
  const auto rec = GeneratePerformance({});
  ASSERT_EQ(rec.frames.size(), 1800u);
  EXPECT_EQ(rec.frame_rate_millihz, 30000u);
  for (size_t i = 1; i < rec.frames.size(); ++i) {
    EXPECT_EQ(rec.frames[i].frame_number, rec.frames[i - 1].frame_number + 1);
    const Micros dt = rec.frames[i].capture_time_us - rec.frames[i - 1].capture_time_us;
    EXPECT_TRUE(dt == 33333 || dt == 33334) << dt;
    EXPECT_TRUE(IsInRange(rec.frames[i].motor));
  }
}

TEST(ScriptedPerformanceTest, JawMovesAtSpeechRateOfThreeToFiveHertz) {
  const auto rec = GeneratePerformance(Clean());
  // Syllables: local maxima of the jaw opening that rise above the held
  // expression's jaw value; count them over speaking time.
  int peaks = 0, speaking_frames = 0;
  for (size_t i = 1; i + 1 < rec.frames.size(); ++i) {
    const float prev = rec.frames[i - 1].motor[kJawOpen], cur = rec.frames[i].motor[kJawOpen],
                next = rec.frames[i + 1].motor[kJawOpen];
    const float lips = rec.frames[i].motor[kDepressorLabiiInferioris];
    if (lips > 1e-4f) ++speaking_frames;
    if (cur > prev && cur >= next && lips > 0.02f) ++peaks;
  }
  ASSERT_GT(speaking_frames, 30 * 20);  // most of the minute is speech
  const double rate = peaks / (speaking_frames / 30.0);
  EXPECT_GE(rate, 3.0);
  EXPECT_LE(rate, 5.0);
}

TEST(ScriptedPerformanceTest, BlinksComeEveryTwoToSixSeconds) {
  const auto rec = GeneratePerformance(Clean());
  std::vector<double> closed;
  bool was_closed = false;
  for (const auto& f : rec.frames) {
    const bool now = f.motor[kUpperEyelidL] > 0.8f && f.motor[kUpperEyelidR] > 0.8f;
    if (now && !was_closed) closed.push_back(f.capture_time_us / 1e6);
    was_closed = now;
  }
  ASSERT_GE(closed.size(), 10u);
  for (size_t i = 1; i < closed.size(); ++i) {
    EXPECT_GE(closed[i] - closed[i - 1], 2.0 - 0.05);
    EXPECT_LE(closed[i] - closed[i - 1], 6.0 + 0.05);
  }
}

TEST(ScriptedPerformanceTest, ExpressionChangesEveryFiveSeconds) {
  const auto rec = GeneratePerformance(Clean());
  // Mid-segment expression muscles (not driven by speech) differ between
  // consecutive 5 s segments.
  const int expression_controls[] = {kZygomaticMajorL, kFrontalisInnerL, kCorrugatorL,
                                     kDepressorAnguliOrisL};
  for (int seg = 0; seg + 1 < 12; ++seg) {
    const auto& a = rec.frames[static_cast<size_t>((seg * 5 + 2.5) * 30)].motor;
    const auto& b = rec.frames[static_cast<size_t>((seg * 5 + 7.5) * 30)].motor;
    double diff = 0;
    for (int c : expression_controls) diff += std::abs(a[c] - b[c]);
    EXPECT_GT(diff, 0.3) << "segments " << seg << " and " << seg + 1;
  }
}

TEST(ScriptedPerformanceTest, HeadMovesContinuouslyAndSlightly) {
  const auto rec = GeneratePerformance(Clean());
  int still = 0;
  for (size_t i = 1; i < rec.frames.size(); ++i) {
    if (rec.frames[i].motor[kHeadYaw] == rec.frames[i - 1].motor[kHeadYaw]) ++still;
    EXPECT_LT(std::abs(rec.frames[i].motor[kHeadTx]), 0.1);
    EXPECT_LT(std::abs(rec.frames[i].motor[kHeadYaw]), 0.3);
  }
  EXPECT_EQ(still, 0);
}

TEST(ScriptedPerformanceTest, JitterHasTheRequestedDeviation) {
  const auto clean = GeneratePerformance(Clean());
  const auto noisy = GeneratePerformance({});
  // head_tx is never clipped, so the difference is the jitter itself.
  double sum = 0, sum_sq = 0;
  const size_t n = clean.frames.size();
  for (size_t i = 0; i < n; ++i) {
    const double d = noisy.frames[i].motor[kHeadTx] - clean.frames[i].motor[kHeadTx];
    sum += d;
    sum_sq += d * d;
  }
  const double sigma = std::sqrt(sum_sq / n - (sum / n) * (sum / n));
  EXPECT_NEAR(sigma, 0.01, 0.001);
}

}  // namespace
}  // namespace mimic
