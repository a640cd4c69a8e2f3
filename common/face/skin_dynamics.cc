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
  std::vector<Eigen::Triplet<double>> kt, ct;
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
      ct.emplace_back(a, b - n_, ks_);
    }
  }
  k_.resize(n_, n_);
  k_.setFromTriplets(kt.begin(), kt.end());
  coupling_.resize(n_, std::max(nb_, 1));
  coupling_.setFromTriplets(ct.begin(), ct.end());
  Eigen::SparseMatrix<double> eye(n_, n_);
  eye.setIdentity();
  const Eigen::SparseMatrix<double> a = (1.0 + h_ * alpha_) * eye + (h_ * beta_ + h_ * h_) * k_;
  step_solver_.compute(a);
  MIMIC_CHECK(step_solver_.info() == Eigen::Success);
  static_solver_.compute(k_);
  MIMIC_CHECK(static_solver_.info() == Eigen::Success);
  Reset();
}

void SkinDynamics::Reset() {
  u_ = Field::Zero(n_, 3);
  v_ = Field::Zero(n_, 3);
  g_prev_ = Field::Zero(n_, 3);
}

SkinDynamics::Field SkinDynamics::Drive(const Field& boundary, const Field& anchor) const {
  Field g = ka_ * anchor;
  if (nb_ > 0) g += coupling_ * boundary;
  return g;
}

void SkinDynamics::Step(const Field& g, const Field& f) {
  // (M + hC + h^2 K) v' = M v + h (g + beta g' + f - K u),  u' = u + h v'.
  const Field g_dot = (g - g_prev_) / h_;
  const Field rhs = v_ + h_ * (g + beta_ * g_dot + f - k_ * u_);
  v_ = step_solver_.solve(rhs);
  u_ += h_ * v_;
  g_prev_ = g;
}

void SkinDynamics::Settle(const Field& g, const Field& f) {
  u_ = static_solver_.solve(g + f);
  v_.setZero();
  g_prev_ = g;
}

SkinDynamics::Field SkinDynamics::Solve(const Field& rhs) const {
  return static_solver_.solve(rhs);
}

bool SkinDynamics::SnapToRest(double eps_u, double eps_v) {
  if (u_.cwiseAbs().maxCoeff() > eps_u || v_.cwiseAbs().maxCoeff() > eps_v) return false;
  u_.setZero();
  v_.setZero();
  return true;
}

}  // namespace mimic
