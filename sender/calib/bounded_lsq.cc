#include "sender/calib/bounded_lsq.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace mimic {
namespace {

Eigen::VectorXd Project(const Eigen::VectorXd& a, const Eigen::VectorXd& lo,
                        const Eigen::VectorXd& hi) {
  return a.cwiseMax(lo).cwiseMin(hi);
}

// Norm of the projected gradient: zero exactly at a KKT point.
double KktResidual(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& a,
                   const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  const Eigen::VectorXd grad = H * a - g;
  double s = 0;
  for (int i = 0; i < a.size(); ++i) {
    double gi = grad(i);
    if (a(i) <= lo(i) && gi > 0) gi = 0;  // pushing further below the bound
    if (a(i) >= hi(i) && gi < 0) gi = 0;
    s += gi * gi;
  }
  return std::sqrt(s);
}

}  // namespace

StatusOr<BoundedLsqResult> SolveBoundedLsq(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                           const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                                           const BoundedLsqOptions& options) {
  const int k = static_cast<int>(A.cols());
  if (k == 0) return InvalidArgument("bounded lsq: no unknowns");
  if (A.rows() != b.size()) return InvalidArgument("bounded lsq: A and b row counts differ");
  if (lo.size() != k || hi.size() != k) return InvalidArgument("bounded lsq: bounds size mismatch");
  if ((lo.array() > hi.array()).any()) return InvalidArgument("bounded lsq: lo > hi");
  if (!A.allFinite() || !b.allFinite() || !lo.allFinite() || !hi.allFinite()) {
    return InvalidArgument("bounded lsq: non-finite input");
  }
  if (options.max_iterations < 1 || !(options.ridge >= 0) || !(options.tolerance > 0)) {
    return InvalidArgument("bounded lsq: bad options");
  }
  Eigen::MatrixXd H = A.transpose() * A;
  const Eigen::VectorXd g = A.transpose() * b;
  const double scale = std::max(H.trace() / k, 1e-300);
  H.diagonal().array() += options.ridge * scale;

  BoundedLsqResult result;
  const double lip = std::max(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(
                                  H, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff(),
                              1e-300);
  const double tol = options.tolerance * (g.norm() + 1);
  Eigen::VectorXd a = Project(Eigen::VectorXd::Zero(k), lo, hi);
  Eigen::VectorXd z = a, prev = a;
  double t = 1;
  int it = 0;
  for (; it < options.max_iterations; ++it) {
    const Eigen::VectorXd next = Project(z - (H * z - g) / lip, lo, hi);
    // Adaptive restart when momentum points uphill (O'Donoghue & Candès 2015).
    if ((z - next).dot(next - a) > 0) {
      t = 1;
      z = a;
      continue;
    }
    const double t_next = 0.5 * (1 + std::sqrt(1 + 4 * t * t));
    prev = a;
    a = next;
    z = a + ((t - 1) / t_next) * (a - prev);
    t = t_next;
    if (it % 16 == 0 && KktResidual(H, g, a, lo, hi) < tol) break;
  }
  // Polish: solve exactly on the free variables with the bound ones fixed.
  std::vector<int> free_idx;
  for (int i = 0; i < k; ++i) {
    if (a(i) > lo(i) && a(i) < hi(i)) free_idx.push_back(i);
  }
  if (!free_idx.empty()) {
    const int f = static_cast<int>(free_idx.size());
    Eigen::MatrixXd Hf(f, f);
    Eigen::VectorXd rhs(f);
    for (int i = 0; i < f; ++i) {
      rhs(i) = g(free_idx[i]);
      for (int j = 0; j < k; ++j) {
        const bool j_free = std::find(free_idx.begin(), free_idx.end(), j) != free_idx.end();
        if (!j_free) rhs(i) -= H(free_idx[i], j) * a(j);
      }
      for (int j = 0; j < f; ++j) Hf(i, j) = H(free_idx[i], free_idx[j]);
    }
    const Eigen::VectorXd af = Hf.ldlt().solve(rhs);
    Eigen::VectorXd candidate = a;
    for (int i = 0; i < f; ++i) candidate(free_idx[i]) = af(i);
    if (candidate.allFinite() && (candidate.array() >= lo.array()).all() &&
        (candidate.array() <= hi.array()).all() &&
        KktResidual(H, g, candidate, lo, hi) <= KktResidual(H, g, a, lo, hi)) {
      a = candidate;
    }
  }
  result.a = a;
  result.iterations = it;
  result.residual_norm = (A * a - b).norm();
  result.kkt_residual = KktResidual(H, g, a, lo, hi);
  return result;
}

}  // namespace mimic
