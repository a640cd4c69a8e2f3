#include "sender/map/rbf.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace mimic {
namespace {

constexpr float kExactTolerance = 1e-4f;

RowMatrixXf RandomMatrix(int rows, int cols, uint32_t seed, float lo = -1, float hi = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(lo, hi);
  RowMatrixXf m(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) m(i, j) = u(rng);
  return m;
}

class RbfKernelTest : public ::testing::TestWithParam<std::tuple<RbfKernel, bool>> {};

TEST_P(RbfKernelTest, ReproducesTrainingPairsExactlyWhenUnregularised) {
  const auto [kernel, affine] = GetParam();
  const RowMatrixXf x = RandomMatrix(12, 5, 1);
  const RowMatrixXf y = RandomMatrix(12, 7, 2, 0, 1);
  RbfOptions o;
  o.kernel = kernel;
  o.affine = affine;
  o.width = 0.8f;
  auto rbf = Rbf::Fit(x, y, o);
  ASSERT_TRUE(rbf.ok()) << rbf.status().ToString();
  EXPECT_EQ(rbf->num_centers(), 12);
  for (int i = 0; i < 12; ++i) {
    auto out = rbf->Evaluate(x.row(i).transpose());
    ASSERT_TRUE(out.ok());
    for (int k = 0; k < 7; ++k) EXPECT_NEAR((*out)(k), y(i, k), kExactTolerance) << i << "," << k;
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllKernels, RbfKernelTest,
    ::testing::Combine(::testing::Values(RbfKernel::kLinear, RbfKernel::kGaussian,
                                         RbfKernel::kMultiquadric, RbfKernel::kThinPlate),
                       ::testing::Bool()));

TEST(RbfTest, LinearKernelMatchesEquationOne) {
  // Two 1-D centres at 0 and 1 with targets 0 and 1: Φ = [[0,1],[1,0]],
  // so c = (1, 0) and Y(x) = |x − 0|·1 + |x − 1|·0 = |x|.
  RowMatrixXf x(2, 1), y(2, 1);
  x << 0, 1;
  y << 0, 1;
  auto rbf = Rbf::Fit(x, y);
  ASSERT_TRUE(rbf.ok());
  EXPECT_NEAR(rbf->weights()(0, 0), 1.0f, 1e-6f);
  EXPECT_NEAR(rbf->weights()(1, 0), 0.0f, 1e-6f);
  Eigen::VectorXf q(1);
  q << 0.25f;
  EXPECT_NEAR((*rbf->Evaluate(q))(0), 0.25f, 1e-6f);
}

TEST(RbfTest, AffineTermReproducesLinearFunctionEverywhere) {
  const RowMatrixXf x = RandomMatrix(10, 3, 3);
  RowMatrixXf y(10, 1);
  for (int i = 0; i < 10; ++i) y(i, 0) = 0.5f + 2 * x(i, 0) - x(i, 2);
  RbfOptions o;
  o.affine = true;
  auto rbf = Rbf::Fit(x, y, o);
  ASSERT_TRUE(rbf.ok());
  Eigen::VectorXf q(3);
  q << 0.3f, -0.9f, 0.7f;
  EXPECT_NEAR((*rbf->Evaluate(q))(0), 0.5f + 0.6f - 0.7f, 1e-3f);
}

TEST(RbfTest, ExactDuplicatesAreMergedAndTheirTargetsAveraged) {
  RowMatrixXf x(4, 2), y(4, 1);
  x << 0, 0, 1, 0, 1, 0, 0, 1;
  y << 0, 0.4f, 0.8f, 1;
  auto rbf = Rbf::Fit(x, y);
  ASSERT_TRUE(rbf.ok());
  EXPECT_EQ(rbf->num_centers(), 3);
  EXPECT_EQ(rbf->merged_examples(), 1);
  Eigen::VectorXf q(2);
  q << 1, 0;
  EXPECT_NEAR((*rbf->Evaluate(q))(0), 0.6f, 1e-5f);
}

TEST(RbfTest, NearDuplicatesGiveFiniteBoundedOutput) {
  // Two frames of "the same" expression, 1e-6 apart, with conflicting
  // targets, among other examples.
  RowMatrixXf x(4, 2), y(4, 1);
  x << 0, 0, 1, 1, 1 + 1e-6f, 1, 0, 1;
  y << 0, 0.2f, 0.9f, 1;
  for (RbfKernel k : {RbfKernel::kLinear, RbfKernel::kGaussian, RbfKernel::kMultiquadric,
                      RbfKernel::kThinPlate}) {
    RbfOptions o;
    o.kernel = k;
    auto rbf = Rbf::Fit(x, y, o);
    ASSERT_TRUE(rbf.ok()) << RbfKernelName(k);
    std::mt19937 rng(4);
    std::uniform_real_distribution<float> u(-0.5f, 1.5f);
    for (int t = 0; t < 200; ++t) {
      Eigen::VectorXf q(2);
      q << u(rng), u(rng);
      const float v = (*rbf->Evaluate(q))(0);
      ASSERT_TRUE(std::isfinite(v));
      EXPECT_LT(std::fabs(v), 10.0f) << RbfKernelName(k);
    }
    Eigen::VectorXf at(2);
    at << 1, 1;
    EXPECT_NEAR((*rbf->Evaluate(at))(0), 0.55f, 1e-3f) << RbfKernelName(k);
  }
}

TEST(RbfTest, NearDuplicatesJustOutsideMergeToleranceStaySane) {
  // 1e-4 apart: kept as separate centres, still an exact, bounded fit.
  RowMatrixXf x(3, 2), y(3, 1);
  x << 0, 0, 1, 1, 1, 1 + 1e-4f;
  y << 0, 0.5f, 0.5f;
  auto rbf = Rbf::Fit(x, y);
  ASSERT_TRUE(rbf.ok());
  EXPECT_EQ(rbf->num_centers(), 3);
  Eigen::VectorXf q(2);
  q << 0.5f, 0.5f;
  const float v = (*rbf->Evaluate(q))(0);
  EXPECT_GT(v, 0.0f);
  EXPECT_LT(v, 0.5f);
}

TEST(RbfTest, AllIdenticalExamplesBecomeTheirMeanTarget) {
  RowMatrixXf x(3, 2), y(3, 2);
  x << 0.3f, 0.3f, 0.3f, 0.3f, 0.3f, 0.3f;
  y << 0, 1, 0.5f, 1, 1, 1;
  auto rbf = Rbf::Fit(x, y);
  ASSERT_TRUE(rbf.ok());
  Eigen::VectorXf q(2);
  q << -1, 2;
  const Eigen::VectorXf v = *rbf->Evaluate(q);
  EXPECT_NEAR(v(0), 0.5f, 1e-6f);
  EXPECT_NEAR(v(1), 1.0f, 1e-6f);
}

TEST(RbfTest, RankDeficientAffineSetIsFiniteAndInterpolates) {
  // Collinear centres in 3-D: the affine block is rank deficient.
  RowMatrixXf x(4, 3), y(4, 1);
  for (int i = 0; i < 4; ++i) x.row(i) << i * 0.3f, i * 0.3f, i * 0.3f;
  y << 0, 0.3f, 0.9f, 1;
  RbfOptions o;
  o.affine = true;
  auto rbf = Rbf::Fit(x, y, o);
  ASSERT_TRUE(rbf.ok());
  EXPECT_LT(rbf->rank(), 4 + 4);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR((*rbf->Evaluate(x.row(i).transpose()))(0), y(i, 0), 1e-4f);
  }
  Eigen::VectorXf off(3);
  off << 1, -1, 0.2f;
  EXPECT_TRUE(std::isfinite((*rbf->Evaluate(off))(0)));
}

TEST(RbfTest, FewerCentresThanAffineTermsStillInterpolates) {
  RowMatrixXf x(2, 6), y(2, 1);
  x.setZero();
  x(0, 0) = 1;
  x(1, 1) = 1;
  y << 0, 1;
  RbfOptions o;
  o.affine = true;
  auto rbf = Rbf::Fit(x, y, o);
  ASSERT_TRUE(rbf.ok());
  EXPECT_NEAR((*rbf->Evaluate(x.row(0).transpose()))(0), 0.0f, 1e-4f);
  EXPECT_NEAR((*rbf->Evaluate(x.row(1).transpose()))(0), 1.0f, 1e-4f);
}

TEST(RbfTest, RidgeSmoothsInsteadOfInterpolating) {
  const RowMatrixXf x = RandomMatrix(20, 2, 5);
  const RowMatrixXf y = RandomMatrix(20, 1, 6, 0, 1);
  RbfOptions o;
  o.kernel = RbfKernel::kGaussian;
  o.width = 0.5f;
  auto exact = Rbf::Fit(x, y, o);
  o.ridge = 1.0f;
  auto smooth = Rbf::Fit(x, y, o);
  ASSERT_TRUE(exact.ok() && smooth.ok());
  double err_exact = 0, err_smooth = 0;
  for (int i = 0; i < 20; ++i) {
    err_exact += std::fabs((*exact->Evaluate(x.row(i).transpose()))(0) - y(i, 0));
    err_smooth += std::fabs((*smooth->Evaluate(x.row(i).transpose()))(0) - y(i, 0));
  }
  EXPECT_LT(err_exact, 1e-3);
  EXPECT_GT(err_smooth, 0.1);
  EXPECT_LT(smooth->weights().norm(), exact->weights().norm());
}

TEST(RbfTest, WrongInputDimensionIsRefused) {
  auto rbf = Rbf::Fit(RandomMatrix(4, 3, 7), RandomMatrix(4, 2, 8));
  ASSERT_TRUE(rbf.ok());
  Eigen::VectorXf q(4);
  q.setZero();
  auto out = rbf->Evaluate(q);
  EXPECT_FALSE(out.ok());
  EXPECT_EQ(out.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(out.status().message().find("expected 3"), std::string::npos);
}

TEST(RbfTest, NonFiniteInputsAreRefused) {
  RowMatrixXf x = RandomMatrix(4, 3, 9);
  const RowMatrixXf y = RandomMatrix(4, 2, 10);
  auto rbf = Rbf::Fit(x, y);
  ASSERT_TRUE(rbf.ok());
  Eigen::VectorXf q = Eigen::VectorXf::Zero(3);
  q(1) = std::nanf("");
  EXPECT_FALSE(rbf->Evaluate(q).ok());
  x(2, 2) = INFINITY;
  EXPECT_FALSE(Rbf::Fit(x, y).ok());
}

TEST(RbfTest, BadOptionsAndShapesAreRefused) {
  const RowMatrixXf x = RandomMatrix(4, 3, 11), y = RandomMatrix(4, 2, 12);
  RbfOptions o;
  o.kernel = RbfKernel::kGaussian;
  o.width = 0;
  EXPECT_FALSE(Rbf::Fit(x, y, o).ok());
  o = {};
  o.ridge = -1;
  EXPECT_FALSE(Rbf::Fit(x, y, o).ok());
  EXPECT_FALSE(Rbf::Fit(x, RandomMatrix(3, 2, 13)).ok());
  EXPECT_FALSE(Rbf::Fit(RowMatrixXf(0, 3), RowMatrixXf(0, 2)).ok());
}

TEST(RbfTest, FromPartsRebuildsTheSameFunction) {
  RbfOptions o;
  o.affine = true;
  auto rbf = Rbf::Fit(RandomMatrix(6, 3, 14), RandomMatrix(6, 2, 15), o);
  ASSERT_TRUE(rbf.ok());
  auto copy = Rbf::FromParts(rbf->options(), rbf->centers(), rbf->weights(), rbf->affine_weights());
  ASSERT_TRUE(copy.ok()) << copy.status().ToString();
  Eigen::VectorXf q(3);
  q << 0.1f, 0.2f, -0.3f;
  EXPECT_TRUE(rbf->Evaluate(q)->isApprox(*copy->Evaluate(q)));
  // Mismatched parts are refused.
  EXPECT_FALSE(Rbf::FromParts(o, rbf->centers(), rbf->weights(), RowMatrixXf()).ok());
  EXPECT_FALSE(Rbf::FromParts(o, rbf->centers(), RandomMatrix(5, 2, 16), rbf->affine_weights()).ok());
}

TEST(RbfTest, KernelNamesRoundTrip) {
  for (RbfKernel k : {RbfKernel::kLinear, RbfKernel::kGaussian, RbfKernel::kMultiquadric,
                      RbfKernel::kThinPlate}) {
    auto parsed = ParseRbfKernel(RbfKernelName(k));
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, k);
  }
  EXPECT_FALSE(ParseRbfKernel("cubic").ok());
}

}  // namespace
}  // namespace mimic
