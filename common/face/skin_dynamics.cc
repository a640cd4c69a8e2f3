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
  scratch_ = Field::Zero(n_, 3);
}

void SkinDynamics::StepSolve(const Field& rhs, Field* x) const {
  // y = P rhs; L z = y; w = D^-1 z; L^T t = w; x = P^T t.
  Field& y = scratch_;
  for (int i = 0; i < n_; ++i) y.row(i) = rhs.row(perm_[i]);
  float* yd = y.data();
  for (int j = 0; j < n_; ++j) {
    const float y0 = yd[3 * j], y1 = yd[3 * j + 1], y2 = yd[3 * j + 2];
    for (int k = l_start_[j]; k < l_start_[j + 1]; ++k) {
      float* yi = yd + 3 * l_index_[k];
      const float lv = l_value_[k];
      yi[0] -= lv * y0;
      yi[1] -= lv * y1;
      yi[2] -= lv * y2;
    }
  }
  for (int j = 0; j < n_; ++j) {
    yd[3 * j] *= d_inv_[j];
    yd[3 * j + 1] *= d_inv_[j];
    yd[3 * j + 2] *= d_inv_[j];
  }
  for (int j = n_ - 1; j >= 0; --j) {
    float s0 = yd[3 * j], s1 = yd[3 * j + 1], s2 = yd[3 * j + 2];
    for (int k = l_start_[j]; k < l_start_[j + 1]; ++k) {
      const float* yi = yd + 3 * l_index_[k];
      const float lv = l_value_[k];
      s0 -= lv * yi[0];
      s1 -= lv * yi[1];
      s2 -= lv * yi[2];
    }
    yd[3 * j] = s0;
    yd[3 * j + 1] = s1;
    yd[3 * j + 2] = s2;
  }
  x->resize(n_, 3);
  for (int i = 0; i < n_; ++i) x->row(perm_[i]) = y.row(i);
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
  Field ku;
  MulK(u_, &ku);
  const float h = static_cast<float>(h_), beta = static_cast<float>(beta_);
  const Field rhs = v_ + h * (g + (beta / h) * (g - g_prev_) + f - ku);
  StepSolve(rhs, &v_);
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
