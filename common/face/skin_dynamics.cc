#include "common/face/skin_dynamics.h"

#include <cmath>

#include "common/base/status.h"

namespace mimic {

SkinDynamics::SkinDynamics(int free_count, int boundary_count,
                           const std::vector<std::array<int, 2>>& edges, const Params& params)
    : n_(free_count), nb_(boundary_count), h_(params.time_step) {
  MIMIC_CHECK(n_ > 0 && h_ > 0 && params.omega > 0);
  ka_ = params.omega * params.omega;
  ks_ = params.lattice_ratio * ka_;
  alpha_ = params.omega;
  beta_ = 1.0 / params.omega;
  std::vector<Eigen::Triplet<double>> kt;
  std::vector<Eigen::Triplet<float>> ct;
  for (int i = 0; i < n_; ++i) kt.emplace_back(i, i, ka_);
  for (const auto& e : edges) {
    const int a = e[0], b = e[1];
    MIMIC_CHECK(a >= 0 && a < n_ && b >= 0 && b < n_ + nb_);
    kt.emplace_back(a, a, ks_);
    if (b < n_) {
      kt.emplace_back(b, b, ks_);
      kt.emplace_back(a, b, -ks_);
      kt.emplace_back(b, a, -ks_);
    } else {
      ct.emplace_back(a, b - n_, static_cast<float>(ks_));
    }
  }
  k_.resize(n_, n_);
  k_.setFromTriplets(kt.begin(), kt.end());
  k_rows_ = k_.cast<float>();
  coupling_.resize(n_, std::max(nb_, 1));
  coupling_.setFromTriplets(ct.begin(), ct.end());
  Eigen::SparseMatrix<double> eye(n_, n_);
  eye.setIdentity();
  const Eigen::SparseMatrix<double> a = (1.0 + h_ * alpha_) * eye + (h_ * beta_ + h_ * h_) * k_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> step_solver;
  step_solver.compute(a);
  MIMIC_CHECK(step_solver.info() == Eigen::Success);
  // Copy the factor into flat arrays for StepSolve.
  const auto& l = step_solver.matrixL().nestedExpression();
  l_start_.assign(l.outerIndexPtr(), l.outerIndexPtr() + n_ + 1);
  for (int j = 0; j < n_; ++j) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(l, j); it; ++it) {
      if (it.row() > j) {
        l_index_.push_back(static_cast<int>(it.row()));
        l_value_.push_back(static_cast<float>(it.value()));
      }
    }
    l_start_[j + 1] = static_cast<int>(l_index_.size());
  }
  d_inv_.resize(n_);
  for (int j = 0; j < n_; ++j) d_inv_[j] = static_cast<float>(1.0 / step_solver.vectorD()[j]);
  perm_.resize(n_);
  const auto& p = step_solver.permutationP().indices();
  // (P b)_{p(i)} = b_i.
  for (int i = 0; i < n_; ++i) perm_[p[i]] = i;
  static_solver_.compute(k_);
  MIMIC_CHECK(static_solver_.info() == Eigen::Success);
  Reset();
}

void SkinDynamics::Reset() {
  u_ = Field::Zero(n_, 3);
  v_ = Field::Zero(n_, 3);
  g_prev_ = Field::Zero(n_, 3);
}

void SkinDynamics::StepSolve(const Field& rhs, Field* x) const {
  // y = P rhs; L z = y; w = D^-1 z; L^T t = w; x = P^T t. Each node's
  // (x, y, z) rides in one padded 4-float lane, so every factor entry costs
  // one SIMD multiply-subtract instead of three scalar ones.
  std::vector<Eigen::Array4f>& y = solve_;
  y.resize(n_);
  for (int i = 0; i < n_; ++i) {
    const auto r = rhs.row(perm_[i]);
    y[i] = Eigen::Array4f(r(0), r(1), r(2), 0.f);
  }
  const int* start = l_start_.data();
  const int* index = l_index_.data();
  const float* value = l_value_.data();
  Eigen::Array4f* yd = y.data();
  for (int j = 0; j < n_; ++j) {
    const Eigen::Array4f yj = yd[j];
    for (int k = start[j], end = start[j + 1]; k < end; ++k) yd[index[k]] -= value[k] * yj;
  }
  for (int j = 0; j < n_; ++j) yd[j] *= d_inv_[j];
  for (int j = n_ - 1; j >= 0; --j) {
    // Two accumulators: one chain of dependent subtractions would wait on
    // the adder's latency at every entry.
    Eigen::Array4f s0 = yd[j], s1 = Eigen::Array4f::Zero();
    int k = start[j];
    const int end = start[j + 1];
    for (; k + 1 < end; k += 2) {
      s0 -= value[k] * yd[index[k]];
      s1 -= value[k + 1] * yd[index[k + 1]];
    }
    if (k < end) s0 -= value[k] * yd[index[k]];
    yd[j] = s0 + s1;
  }
  x->resize(n_, 3);
  for (int i = 0; i < n_; ++i) x->row(perm_[i]) = y[i].head<3>().transpose();
}

void SkinDynamics::MulK(const Field& u, Field* out) const {
  out->resize(n_, 3);
  const float* ud = u.data();
  float* od = out->data();
  for (int i = 0; i < n_; ++i) {
    float s0 = 0, s1 = 0, s2 = 0;
    for (Eigen::SparseMatrix<float, Eigen::RowMajor>::InnerIterator it(k_rows_, i); it; ++it) {
      const float* uj = ud + 3 * it.col();
      s0 += it.value() * uj[0];
      s1 += it.value() * uj[1];
      s2 += it.value() * uj[2];
    }
    od[3 * i] = s0;
    od[3 * i + 1] = s1;
    od[3 * i + 2] = s2;
  }
}

SkinDynamics::Field SkinDynamics::Drive(const Field& boundary, const Field& anchor) const {
  Field g = static_cast<float>(ka_) * anchor;
  if (nb_ > 0) g += coupling_ * boundary;
  return g;
}

void SkinDynamics::Step(const Field& g, const Field& f) {
  // (M + hC + h^2 K) v' = M v + h (g + beta g' + f - K u),  u' = u + h v'.
  MulK(u_, &ku_);
  const float h = static_cast<float>(h_), beta = static_cast<float>(beta_);
  rhs_.noalias() = v_ + h * (g + (beta / h) * (g - g_prev_) + f - ku_);
  StepSolve(rhs_, &v_);
  u_ += h * v_;
  g_prev_ = g;
}

void SkinDynamics::Settle(const Field& g, const Field& f) {
  u_ = Solve(g + f);
  v_.setZero();
  g_prev_ = g;
}

SkinDynamics::Field SkinDynamics::Solve(const Field& rhs) const {
  const Eigen::MatrixX3d b = rhs.cast<double>();
  const Eigen::MatrixX3d x = static_solver_.solve(b);
  return x.cast<float>();
}

bool SkinDynamics::SnapToRest(double eps_u, double eps_v) {
  if (u_.cwiseAbs().maxCoeff() > eps_u || v_.cwiseAbs().maxCoeff() > eps_v) return false;
  u_.setZero();
  v_.setZero();
  return true;
}

}  // namespace mimic
