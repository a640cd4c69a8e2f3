// Rbf: the radial basis function interpolator that connects perception to
// action (paper §5, eq. 1). It maps a region's view scores X (normalised
// correlations, unitless, in [-1, 1]) to a subset of the motor vector Y
// (activations in [0, 1]).
//
//   Y(X) = Σ_{i=1..n} c_i g(‖X − X_i‖)  [ + a_0 + A X ]            (paper eq. 1)
//
// X_i are the example scores (the centres), c_i ∈ R^m the weights, g the
// radial function. The paper uses the linear ramp g(r) = r; also offered:
//   Gaussian       g(r) = exp(−(r/w)²)
//   multiquadric   g(r) = sqrt(r² + w²)
//   thin plate     g(r) = r² log r   (g(0) = 0)
// with w the kernel width. The optional affine term a_0 + A X (Poggio &
// Girosi's polynomial term) adds the side condition Σ c_i [1, X_i] = 0.
//
// Fit (Poggio & Girosi, "A theory of networks for approximation and
// learning", MIT AI Lab TR-1140, 1989, the "pseudo-inverse method"): with
// Φ_ij = g(‖X_i − X_j‖), P = [1 X_i] (n × (d+1)) and ridge weight λ ≥ 0,
//
//   [ Φ + λI   P ] [ C ]   [ Y ]
//   [ Pᵀ       0 ] [ A ] = [ 0 ]        (without affine: (Φ + λI) C = Y)
//
// (for the linear ramp and the multiquadric, where −g is the conditionally
// positive definite function, the regulariser enters as Φ − λI), solved
// with the SVD pseudo-inverse in double precision; singular values
// below `rcond` × the largest are dropped. With λ = 0 and distinct centres
// the fit reproduces every training pair exactly. Examples whose centres
// are closer than `merge_tolerance` × the set's diameter are merged first
// (their targets averaged): two frames of one expression must not become a
// near-singular pair with huge opposing weights. Rank-deficient sets (e.g.
// affine term with collinear centres) get the minimum-norm least-squares
// solution; a set that collapses to one centre becomes that centre's target
// as a constant. Nothing the fit produces is ever NaN or infinite: a
// non-finite input is refused with a Status.
//
// Evaluation costs n·(d + m) multiply-adds plus n square roots and does not
// allocate (Evaluate into a caller's buffer).
//
// Thread-safety: a value; const methods are safe from any thread.
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "common/base/status.h"

namespace mimic {

enum class RbfKernel : uint8_t { kLinear = 1, kGaussian = 2, kMultiquadric = 3, kThinPlate = 4 };

const char* RbfKernelName(RbfKernel kernel);
// Parses "linear" | "gaussian" | "multiquadric" | "thin_plate".
StatusOr<RbfKernel> ParseRbfKernel(const std::string& name);

struct RbfOptions {
  RbfKernel kernel = RbfKernel::kLinear;
  // Divide X (and every X_i) by its Euclidean norm before anything else.
  // Sensor noise, blur and small pose mismatch lower all of a region's
  // correlations together; the normalised pattern is what tells
  // expressions apart. Off reproduces the paper exactly.
  bool normalize_input = false;
  float width = 1.0f;   // w for Gaussian and multiquadric; unused otherwise
  bool affine = false;  // add the a_0 + A X term
  float ridge = 0.0f;   // λ; 0 interpolates exactly (see Fit for its sign)
  double rcond = 1e-10;            // relative singular-value cut-off
  double merge_tolerance = 1e-6;   // relative to the centres' diameter
};

// Row-major so a centre or a weight row is contiguous.
using RowMatrixXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Input dimension up to which normalize_input evaluates without allocating.
inline constexpr int kMaxNormalizedDim = 256;

class Rbf {
 public:
  Rbf() = default;

  // Fits to n examples: `centers` is n × d (the X_i), `targets` n × m (the
  // Y_i). Refuses empty sets, mismatched row counts, non-finite values and
  // bad options (width ≤ 0 for kernels that use it, negative ridge).
  static StatusOr<Rbf> Fit(const RowMatrixXf& centers, const RowMatrixXf& targets,
                           const RbfOptions& options = {});

  // Rebuilds a fitted interpolator from stored parts (a profile): `weights`
  // n × m, `affine_weights` (d+1) × m or empty when !options.affine.
  // Validates every size and value.
  static StatusOr<Rbf> FromParts(const RbfOptions& options, const RowMatrixXf& centers,
                                 const RowMatrixXf& weights, const RowMatrixXf& affine_weights);

  // y (size m) = Y(x). `x` must have size input_dim() (kInvalidArgument
  // otherwise); a non-finite x is refused too.
  Status Evaluate(const Eigen::Ref<const Eigen::VectorXf>& x, Eigen::Ref<Eigen::VectorXf> y) const;
  StatusOr<Eigen::VectorXf> Evaluate(const Eigen::Ref<const Eigen::VectorXf>& x) const;

  // Unchecked fast path for callers that validated sizes once: x has
  // input_dim() floats, y output_dim() floats.
  void EvaluateUnchecked(const float* x, float* y) const;

  bool fitted() const { return centers_.rows() > 0; }
  int num_centers() const { return static_cast<int>(centers_.rows()); }
  int input_dim() const { return input_dim_; }
  int output_dim() const { return output_dim_; }
  // Examples merged away as near-duplicates during Fit.
  int merged_examples() const { return merged_; }
  // Numerical rank of the fitted system (diagnostics).
  int rank() const { return rank_; }

  const RbfOptions& options() const { return options_; }
  // The model as used at evaluation time; `options().affine` may be true
  // even if Fit was asked for none, when the set collapsed to one centre.
  const RowMatrixXf& centers() const { return centers_; }
  const RowMatrixXf& weights() const { return weights_; }
  const RowMatrixXf& affine_weights() const { return affine_; }

  // g(r) for this interpolator's kernel.
  float Kernel(float r) const;

 private:
  RbfOptions options_;
  int input_dim_ = 0;
  int output_dim_ = 0;
  int merged_ = 0;
  int rank_ = 0;
  RowMatrixXf centers_;  // n × d
  RowMatrixXf weights_;  // n × m
  RowMatrixXf affine_;   // (d+1) × m, or 0 × 0
};

}  // namespace mimic
