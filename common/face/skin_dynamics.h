// SkinDynamics: the facial tissue as a layered mass-spring lattice,
// linearised about the rest shape, integrated with backward Euler at a
// fixed step. Lengths in mm, time in s, unit node mass.
//
// Model (after Terzopoulos & Waters 1990, "Physically-based facial
// modelling, analysis and animation"): the skin layer is the lattice of
// surface edges (stiffness ks); each skin node is tied to the bone under
// it by a fascia spring (stiffness ka) whose far end moves with that bone
// (skull: fixed; mandible: the jaw rotation times the node's jaw weight).
// Boundary nodes (bone, teeth, kinematic lids) have prescribed
// displacement. For the free nodes' displacement u (n x 3):
//     M u'' + C u' + K u = g(t) + beta g'(t) + f(a)
//     K = ks L + ka I      (L: lattice Laplacian incl. edges to boundary nodes)
//     g = ks * sum_{boundary neighbours j} u_j  +  ka * b(t)
//     C = alpha M + beta K                     (Rayleigh damping)
//     f = ka * sum_m a_m W_m                   (W_m: Waters field of control m)
// Forcing by ka W_m means an isolated node would settle exactly on Waters'
// displacement; the lattice spreads it to the neighbours. alpha = omega and
// beta = 1/omega make the slowest (fascia) mode critically damped and the
// stiffer lattice modes overdamped, so a step settles without ringing.
//
// Why this choice: linearised springs give a constant matrix, factored
// once, so each step is one sparse solve (fast enough for 60 Hz on one
// core), backward Euler is unconditionally stable under any input, the
// state is always rest + displacement (no drift, order-independent), Y = 0
// gives u = 0 exactly, static equilibrium is one solve, and displacement is
// linear in the muscle activations -- so the per-muscle displacement fields
// the calibration fits against are exact. The price is that large
// rotations of the tissue are not modelled (faces stay within ~20 mm).
//
// Thread-safety: not thread-safe; one owner.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

namespace mimic {

class SkinDynamics {
 public:
  // One row (x, y, z) per free node; row-major so a node's three
  // components sit together for the interleaved solves below.
  using Field = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;

  struct Params {
    double omega = 42.0;         // rad/s, fascia mode (ka = omega^2 with unit mass)
    double lattice_ratio = 3.0;  // ks / ka
    double time_step = 1.0 / 180.0;
  };

  // `free_count` free nodes; `edges` between free nodes (indices < n) or a
  // free node and a boundary slot (index >= n: boundary slot index - n).
  SkinDynamics(int free_count, int boundary_count, const std::vector<std::array<int, 2>>& edges,
               const Params& params);

  int free_count() const { return n_; }
  int boundary_count() const { return nb_; }
  double time_step() const { return h_; }
  double anchor_stiffness() const { return ka_; }

  // Drive for the next steps: boundary displacements (nb x 3), bone anchor
  // displacements under each free node (n x 3), muscle force (n x 3).
  // g is assembled from the first two.
  Field Drive(const Field& boundary, const Field& anchor) const;

  // One backward-Euler step with drive g (assembled) and force f.
  void Step(const Field& g, const Field& f);

  // Static equilibrium for drive g and force f; zero velocity.
  void Settle(const Field& g, const Field& f);
  // Static solution without touching the state.
  Field Solve(const Field& rhs) const;

  // Sets the state exactly to rest if it is within `eps` of it.
  bool SnapToRest(double eps_u, double eps_v);
  void Reset();

  const Field& displacement() const { return u_; }
  const Field& velocity() const { return v_; }

 private:
  int n_, nb_;
  double h_, ka_, ks_, alpha_, beta_;
  // The step matrix A = M + hC + h^2 K is factored once (P A P^T = L D L^T,
  // Eigen's SimplicialLDLT with AMD ordering); the per-step solve walks the
  // factor once for all three coordinates, in single precision and 4-wide
  // SIMD lanes (the 60 Hz frame measured ~25 % less CPU than with scalar
  // 3-wide loops).
  void StepSolve(const Field& rhs, Field* x) const;
  void MulK(const Field& u, Field* out) const;

  Eigen::SparseMatrix<double> k_;                         // K (n x n)
  Eigen::SparseMatrix<float, Eigen::RowMajor> k_rows_;    // K, for MulK
  Eigen::SparseMatrix<float, Eigen::RowMajor> coupling_;  // ks on free-boundary edges (n x nb)
  std::vector<int> perm_;               // factor permutation: row i of PAP^T is perm_[i]
  std::vector<int> l_start_, l_index_;  // strictly lower L, column-compressed
  std::vector<float> l_value_, d_inv_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> static_solver_;  // K
  mutable std::vector<Eigen::Array4f> solve_;  // StepSolve's work vector, padded xyz0
  Field ku_, rhs_;                             // Step's work fields
  Field u_, v_, g_prev_;
  bool have_prev_ = false;
};

}  // namespace mimic
