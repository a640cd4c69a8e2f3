// The landmark-taught read-out: a ridge fit whose swing is restored.
#include "sender/calib/linear_readout.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace mimic {
namespace {

// Scores that see a label only through noise: x = label + noise, so the
// least-squares fit shrinks toward the label's mean.
void NoisyScores(int n, double noise, RowMatrixXf* x, RowMatrixXf* y) {
  std::mt19937 rng(3);
  std::normal_distribution<float> e(0.f, static_cast<float>(noise));
  std::uniform_real_distribution<float> u(0.f, 1.f);
  x->resize(n, 2);
  y->resize(n, 1);
  for (int i = 0; i < n; ++i) {
    const float label = u(rng) < 0.1f ? 0.9f : 0.1f;  // a blink now and then
    (*y)(i, 0) = label;
    (*x)(i, 0) = label + e(rng);
    (*x)(i, 1) = -label + e(rng);
  }
}

double Spread(const Eigen::VectorXf& v) {
  return std::sqrt((v.array() - v.mean()).square().mean());
}

Eigen::VectorXf Predict(const Rbf& rbf, const RowMatrixXf& x) {
  Eigen::VectorXf out(x.rows());
  for (int i = 0; i < x.rows(); ++i) {
    const Eigen::VectorXf xi = x.row(i).transpose();
    out(i) = rbf.Evaluate(xi).value()(0);
  }
  return out;
}

TEST(LinearReadoutTest, PlainRidgeShrinksANoisySwing) {
  RowMatrixXf x, y;
  NoisyScores(400, 0.3, &x, &y);
  auto rbf = FitLinearReadout(x, y, 1e-3);
  ASSERT_TRUE(rbf.ok()) << rbf.status().ToString();
  const Eigen::VectorXf fit = Predict(*rbf, x);
  EXPECT_LT(Spread(fit), 0.85 * Spread(y.col(0)));
  EXPECT_NEAR(fit.mean(), y.col(0).mean(), 1e-3);
}

TEST(LinearReadoutTest, RestoredSwingMatchesTheLabelsAndKeepsTheMean) {
  RowMatrixXf x, y;
  NoisyScores(400, 0.3, &x, &y);
  auto plain = FitLinearReadout(x, y, 1e-3);
  auto restored = FitLinearReadout(x, y, 1e-3, 1.5);
  ASSERT_TRUE(plain.ok() && restored.ok());
  const Eigen::VectorXf a = Predict(*plain, x), b = Predict(*restored, x);
  EXPECT_NEAR(Spread(b), Spread(y.col(0)), 0.01 * Spread(y.col(0)));
  EXPECT_NEAR(b.mean(), a.mean(), 1e-4);
  // The same direction: a rescaling, not a different fit.
  for (int i = 0; i < x.rows(); ++i) {
    EXPECT_NEAR(b(i) - b.mean(), (a(i) - a.mean()) * Spread(b) / Spread(a), 1e-4);
  }
}

TEST(LinearReadoutTest, TheGainIsBoundedWhereTheScoresSeeLittle) {
  RowMatrixXf x, y;
  NoisyScores(400, 3.0, &x, &y);  // the scores barely see the label
  auto plain = FitLinearReadout(x, y, 1e-3);
  auto restored = FitLinearReadout(x, y, 1e-3, 1.5);
  ASSERT_TRUE(plain.ok() && restored.ok());
  EXPECT_NEAR(Spread(Predict(*restored, x)), 1.5 * Spread(Predict(*plain, x)), 1e-4);
}

}  // namespace
}  // namespace mimic
