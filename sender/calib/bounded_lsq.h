// Bounded linear least squares for user-driven calibration: the muscle
// activations a that best explain an observed image motion b as a sum of
// per-muscle displacement fields (columns of A), with each activation kept
// in its range:
//
//   minimise ½‖A a − b‖² + ½ μ‖a‖²   subject to  lo ≤ a ≤ hi
//
// Solved by accelerated projected gradient (FISTA with adaptive restart;
// Beck & Teboulle, SIAM J. Imaging Sci. 2(1), 2009) on the normal equations
// H = AᵀA + μI, g = Aᵀb, step 1/L with L = ‖H‖₂, followed by an exact
// solve on the free set (variables strictly inside their bounds) when it
// keeps the solution feasible. Convergence is judged by the projected-
// gradient KKT residual. The problem is convex, so the result is the global
// minimiser; with columns that are (nearly) collinear the ridge μ picks the
// smaller-norm split.
//
// Sizes: A is rows × k with k ≤ a few dozen (one column per muscle);
// H is k × k, so the iterations cost O(k²) each, independent of rows.
//
// Thread-safety: pure function.
#pragma once

#include <Eigen/Core>

#include "common/base/status.h"

namespace mimic {

struct BoundedLsqOptions {
  double ridge = 1e-6;         // μ, relative to trace(AᵀA)/k
  int max_iterations = 5000;
  double tolerance = 1e-9;     // KKT residual, relative to ‖Aᵀb‖ + 1
};

struct BoundedLsqResult {
  Eigen::VectorXd a;
  int iterations = 0;
  double residual_norm = 0;    // ‖A a − b‖
  double kkt_residual = 0;     // projected-gradient norm at a
};

// Refuses mismatched sizes, lo > hi and non-finite input.
StatusOr<BoundedLsqResult> SolveBoundedLsq(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                           const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                                           const BoundedLsqOptions& options = {});

}  // namespace mimic
