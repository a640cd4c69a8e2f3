#include "sender/calib/bounded_lsq.h"

#include <random>

#include <gtest/gtest.h>

namespace mimic {
namespace {

constexpr double kTol = 1e-6;

Eigen::MatrixXd RandomA(int rows, int cols, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, 1);
  Eigen::MatrixXd a(rows, cols);
  for (int i = 0; i < a.size(); ++i) a.data()[i] = n(rng);
  return a;
}

TEST(BoundedLsqTest, RecoversInteriorSolutionExactly) {
  const Eigen::MatrixXd A = RandomA(200, 10, 1);
  Eigen::VectorXd truth(10);
  truth << 0.1, 0.5, 0.9, 0.3, 0.7, 0.2, 0.4, 0.6, 0.8, 0.05;
  BoundedLsqOptions o;
  o.ridge = 0;
  auto r = SolveBoundedLsq(A, A * truth, Eigen::VectorXd::Zero(10), Eigen::VectorXd::Ones(10), o);
  ASSERT_TRUE(r.ok());
  EXPECT_LT((r->a - truth).norm(), kTol);
  EXPECT_LT(r->residual_norm, 1e-6);
}

TEST(BoundedLsqTest, ClipsToBoundsWhereTheUnconstrainedOptimumLiesOutside) {
  const Eigen::MatrixXd A = RandomA(100, 6, 2);
  Eigen::VectorXd truth(6);
  truth << -0.5, 1.7, 0.4, 0.0, 1.0, 0.6;
  const Eigen::VectorXd lo = Eigen::VectorXd::Zero(6), hi = Eigen::VectorXd::Ones(6);
  BoundedLsqOptions o;
  o.ridge = 0;
  auto r = SolveBoundedLsq(A, A * truth, lo, hi, o);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE((r->a.array() >= 0).all() && (r->a.array() <= 1).all());
  EXPECT_NEAR(r->a(0), 0.0, 1e-9);
  EXPECT_NEAR(r->a(1), 1.0, 1e-9);
  EXPECT_LT(r->kkt_residual, 1e-6);
  // No feasible point does better (random feasible probes).
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  const double best = (A * r->a - A * truth).squaredNorm();
  for (int t = 0; t < 2000; ++t) {
    Eigen::VectorXd p(6);
    for (int i = 0; i < 6; ++i) p(i) = u(rng);
    EXPECT_GE((A * p - A * truth).squaredNorm(), best - 1e-9);
  }
}

TEST(BoundedLsqTest, CollinearColumnsStayFiniteAndFeasible) {
  Eigen::MatrixXd A = RandomA(50, 3, 4);
  A.col(2) = A.col(1);  // two muscles with the same displacement field
  Eigen::VectorXd b = A.col(1) * 0.8;
  auto r = SolveBoundedLsq(A, b, Eigen::VectorXd::Zero(3), Eigen::VectorXd::Ones(3));
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->a.allFinite());
  EXPECT_NEAR(r->a(1) + r->a(2), 0.8, 1e-4);
  EXPECT_NEAR(r->a(1), r->a(2), 1e-3);  // the ridge splits evenly
}

TEST(BoundedLsqTest, ZeroMotionGivesZeroActivation) {
  const Eigen::MatrixXd A = RandomA(30, 4, 5);
  auto r = SolveBoundedLsq(A, Eigen::VectorXd::Zero(30), Eigen::VectorXd::Zero(4),
                           Eigen::VectorXd::Ones(4));
  ASSERT_TRUE(r.ok());
  EXPECT_LT(r->a.norm(), 1e-12);
}

TEST(BoundedLsqTest, BadInputIsRefused) {
  const Eigen::MatrixXd A = RandomA(10, 3, 6);
  const Eigen::VectorXd lo = Eigen::VectorXd::Zero(3), hi = Eigen::VectorXd::Ones(3);
  EXPECT_FALSE(SolveBoundedLsq(A, Eigen::VectorXd::Zero(9), lo, hi).ok());
  EXPECT_FALSE(SolveBoundedLsq(A, Eigen::VectorXd::Zero(10), hi, lo * 0 - hi).ok());
  Eigen::VectorXd b = Eigen::VectorXd::Zero(10);
  b(3) = NAN;
  EXPECT_FALSE(SolveBoundedLsq(A, b, lo, hi).ok());
  EXPECT_FALSE(SolveBoundedLsq(Eigen::MatrixXd(10, 0), Eigen::VectorXd::Zero(10),
                               Eigen::VectorXd(0), Eigen::VectorXd(0))
                   .ok());
}

}  // namespace
}  // namespace mimic
