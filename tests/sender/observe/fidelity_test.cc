#include "sender/observe/fidelity.h"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace mimic {
namespace {

constexpr double kTolerance = 1e-9;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> Noise(int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, 1);
  std::vector<double> v(n);
  for (double& x : v) x = g(rng);
  return v;
}

TEST(FidelityTest, LinearRelationsCorrelateFullyWithTheirSign) {
  const std::vector<double> a = Noise(200, 1);
  std::vector<double> up, down;
  for (double x : a) up.push_back(3 * x + 7), down.push_back(-0.5 * x + 100);
  const Correlation c = Pearson(a, up);
  EXPECT_TRUE(c.defined);
  EXPECT_EQ(c.pairs, 200);
  EXPECT_NEAR(c.r, 1.0, kTolerance);
  EXPECT_NEAR(Pearson(a, down).r, -1.0, kTolerance);
}

TEST(FidelityTest, IndependentNoiseCorrelatesNearZero) {
  EXPECT_NEAR(Pearson(Noise(5000, 2), Noise(5000, 3)).r, 0.0, 0.05);
}

TEST(FidelityTest, KnownSmallSampleMatchesHandComputation) {
  // a = 1,2,3,4; b = 2,1,4,3: centred sums Σab = 3, Σa² = Σb² = 5 → r = 0.6.
  const std::vector<double> a = {1, 2, 3, 4}, b = {2, 1, 4, 3};
  EXPECT_NEAR(Pearson(a, b).r, 0.6, kTolerance);
}

TEST(FidelityTest, FramesMissingOnEitherSideAreLeftOut) {
  std::vector<double> a = {1, 2, kNaN, 4, 5, 6}, b = {2, 4, 100, 8, kNaN, 12};
  const Correlation c = Pearson(a, b);
  EXPECT_EQ(c.pairs, 4);
  EXPECT_NEAR(c.r, 1.0, kTolerance);
}

TEST(FidelityTest, AConstantSignalHasNoCorrelation) {
  const std::vector<double> a = Noise(50, 4), flat(50, 0.25);
  const Correlation c = Pearson(a, flat);
  EXPECT_FALSE(c.defined);
  EXPECT_EQ(c.r, 0.0);
  EXPECT_FALSE(Pearson(std::vector<double>{1, 2}, std::vector<double>{1, 2}).defined);
}

TEST(FidelityTest, BestLagFindsHowLateTheOutputIs) {
  const std::vector<double> a = Noise(300, 5);
  std::vector<double> b(300, kNaN);
  for (int i = 7; i < 300; ++i) b[i] = 2 * a[i - 7] + 1;
  const LaggedCorrelation best = BestLagCorrelation(a, b, 30);
  EXPECT_EQ(best.lag, 7);
  EXPECT_NEAR(best.correlation.r, 1.0, kTolerance);
  // Beyond the allowed lags the match is not found.
  EXPECT_LT(BestLagCorrelation(a, b, 5).correlation.r, 0.5);
}

TEST(FidelityTest, AnInvertedOutputIsNotRescuedByTheLagSearch) {
  const std::vector<double> a = Noise(300, 6);
  std::vector<double> b;
  for (double x : a) b.push_back(-x);
  EXPECT_LT(BestLagCorrelation(a, b, 10).correlation.r, 0.2);
}

TEST(FidelityTest, JointLagServesEverySignalOfTheChain) {
  const std::vector<double> a1 = Noise(400, 7), a2 = Noise(400, 8);
  std::vector<double> b1(400, kNaN), b2(400, kNaN);
  for (int i = 4; i < 400; ++i) b1[i] = a1[i - 4], b2[i] = a2[i - 4] * 0.3;
  EXPECT_EQ(BestJointLag({a1, a2}, {b1, b2}, 20), 4);
}

TEST(FidelityTest, MedianOfFiniteValues) {
  EXPECT_EQ(FiniteMedian(std::vector<double>{3, kNaN, 1, 2}), 2);
  EXPECT_EQ(FiniteMedian(std::vector<double>{4, 1, 3, 2}), 2.5);
  EXPECT_TRUE(std::isnan(FiniteMedian(std::vector<double>{kNaN})));
}

TEST(FidelityTest, NearestSampleWithinTheGapOrNothing) {
  const std::vector<double> t = {0.0, 0.1, 0.2, 0.3}, v = {10, 11, 12, 13};
  const std::vector<double> q = {-0.01, 0.04, 0.06, 0.31, 0.5};
  const std::vector<double> out = SampleNearest(t, v, q, 0.05);
  EXPECT_EQ(out[0], 10);
  EXPECT_EQ(out[1], 10);
  EXPECT_EQ(out[2], 11);
  EXPECT_EQ(out[3], 13);
  EXPECT_TRUE(std::isnan(out[4]));
}

TEST(FidelityTest, RunsAreMaximal) {
  const std::vector<Event> e = Runs({false, true, true, false, true, false, false, true});
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0].first, 1);
  EXPECT_EQ(e[0].last, 2);
  EXPECT_EQ(e[1].first, 4);
  EXPECT_EQ(e[1].last, 4);
  EXPECT_EQ(e[2].first, 7);
  EXPECT_EQ(e[2].last, 7);
}

TEST(FidelityTest, ObserverBlinksAreDipsBelowSeventyPercentOfTheMedian) {
  std::vector<double> ear(100, 0.30);
  for (int i = 20; i < 24; ++i) ear[i] = 0.10;
  ear[50] = 0.22;  // 73 % of the median: a squint, not a blink
  ear[51] = 0.20;  // 67 %: a blink frame
  ear[70] = kNaN;  // face lost: not a blink
  const std::vector<Event> e = Runs(ObserverBlinkFrames(ear));
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].first, 20);
  EXPECT_EQ(e[0].last, 23);
  EXPECT_EQ(e[1].first, 51);
  EXPECT_EQ(e[1].last, 51);
}

TEST(FidelityTest, LidEventsMatchWithinThreeFramesOneToOne) {
  const std::vector<Event> observed = {{10, 12}, {40, 42}, {80, 81}};
  // Two within 3 frames of the first (only one may take it), one 5 frames
  // after the second (too late), one made up, none for the third.
  const std::vector<Event> produced = {{13, 13}, {15, 16}, {47, 48}, {60, 61}};
  const EventMatch m = MatchEvents(observed, produced, 3);
  EXPECT_EQ(m.observed, 3);
  EXPECT_EQ(m.produced, 4);
  EXPECT_EQ(m.matched, 1);
  EXPECT_NEAR(m.f1, 2.0 / 7.0, kTolerance);
  EXPECT_NEAR(m.precision, 0.25, kTolerance);
  EXPECT_NEAR(m.recall, 1.0 / 3.0, kTolerance);
}

TEST(FidelityTest, PerfectBlinksScoreOneAndNoBlinksAtAllScoreOne) {
  const std::vector<Event> e = {{5, 7}, {30, 31}};
  EXPECT_NEAR(MatchEvents(e, e).f1, 1.0, kTolerance);
  EXPECT_NEAR(MatchEvents({}, {}).f1, 1.0, kTolerance);
  EXPECT_NEAR(MatchEvents(e, {}).f1, 0.0, kTolerance);
  EXPECT_NEAR(MatchEvents({}, e).f1, 0.0, kTolerance);
}

TEST(FidelityTest, LidAboveHalfIsAMimicBlinkFrame) {
  const std::vector<bool> on = FramesAbove(std::vector<double>{0.2, 0.5, 0.51, kNaN, 0.9}, 0.5);
  EXPECT_EQ(on, (std::vector<bool>{false, false, true, false, true}));
}

}  // namespace
}  // namespace mimic
