#include "sender/map/rbf.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/SVD>

namespace mimic {
namespace {

// Below this norm a score vector carries no pattern to normalise.
constexpr double kMinNorm = 1e-6;

template <typename T>
T KernelValue(RbfKernel kernel, T width, T r) {
  switch (kernel) {
    case RbfKernel::kLinear:
      return r;
    case RbfKernel::kGaussian: {
      const T s = r / width;
      return std::exp(-s * s);
    }
    case RbfKernel::kMultiquadric:
      return std::sqrt(r * r + width * width);
    case RbfKernel::kThinPlate:
      return r > T(0) ? r * r * std::log(r) : T(0);
  }
  return r;
}

// Tikhonov regularisation adds λ‖f‖² in the kernel's native space. For
// the linear ramp and the multiquadric it is −g that is conditionally
// positive definite, so their λ enters with a minus sign; adding it would
// push one of Φ's eigenvalues through zero instead of away from it.
double RidgeSign(RbfKernel k) {
  return k == RbfKernel::kLinear || k == RbfKernel::kMultiquadric ? -1.0 : 1.0;
}

bool UsesWidth(RbfKernel k) { return k == RbfKernel::kGaussian || k == RbfKernel::kMultiquadric; }

Status CheckOptions(const RbfOptions& o) {
  if (o.kernel != RbfKernel::kLinear && o.kernel != RbfKernel::kGaussian &&
      o.kernel != RbfKernel::kMultiquadric && o.kernel != RbfKernel::kThinPlate) {
    return InvalidArgument("rbf: unknown kernel " + std::to_string(static_cast<int>(o.kernel)));
  }
  if (UsesWidth(o.kernel) && !(std::isfinite(o.width) && o.width > 0)) {
    return InvalidArgument(std::string("rbf: kernel width must be finite and > 0 for ") +
                           RbfKernelName(o.kernel));
  }
  if (!(std::isfinite(o.ridge) && o.ridge >= 0)) {
    return InvalidArgument("rbf: ridge must be finite and >= 0");
  }
  if (!(std::isfinite(o.rcond) && o.rcond >= 0 && o.rcond < 1)) {
    return InvalidArgument("rbf: rcond must be in [0, 1)");
  }
  if (!(std::isfinite(o.merge_tolerance) && o.merge_tolerance >= 0 && o.merge_tolerance < 1)) {
    return InvalidArgument("rbf: merge_tolerance must be in [0, 1)");
  }
  return Status::Ok();
}

}  // namespace

const char* RbfKernelName(RbfKernel kernel) {
  switch (kernel) {
    case RbfKernel::kLinear: return "linear";
    case RbfKernel::kGaussian: return "gaussian";
    case RbfKernel::kMultiquadric: return "multiquadric";
    case RbfKernel::kThinPlate: return "thin_plate";
  }
  return "?";
}

StatusOr<RbfKernel> ParseRbfKernel(const std::string& name) {
  if (name == "linear") return RbfKernel::kLinear;
  if (name == "gaussian") return RbfKernel::kGaussian;
  if (name == "multiquadric") return RbfKernel::kMultiquadric;
  if (name == "thin_plate" || name == "thin-plate") return RbfKernel::kThinPlate;
  return InvalidArgument("unknown RBF kernel '" + name +
                         "' (linear, gaussian, multiquadric, thin_plate)");
}

float Rbf::Kernel(float r) const { return KernelValue<float>(options_.kernel, options_.width, r); }

StatusOr<Rbf> Rbf::Fit(const RowMatrixXf& centers, const RowMatrixXf& targets,
                       const RbfOptions& options) {
  MIMIC_RETURN_IF_ERROR(CheckOptions(options));
  if (centers.rows() == 0) return InvalidArgument("rbf: no examples to fit");
  if (centers.cols() == 0) return InvalidArgument("rbf: input dimension is 0");
  if (targets.cols() == 0) return InvalidArgument("rbf: output dimension is 0");
  if (targets.rows() != centers.rows()) {
    return InvalidArgument("rbf: " + std::to_string(centers.rows()) + " centres but " +
                           std::to_string(targets.rows()) + " targets");
  }
  if (!centers.allFinite()) return InvalidArgument("rbf: non-finite value in the centres");
  if (options.normalize_input && centers.cols() > kMaxNormalizedDim) {
    return InvalidArgument("rbf: input normalisation supports at most " +
                           std::to_string(kMaxNormalizedDim) + " dimensions");
  }
  if (!targets.allFinite()) return InvalidArgument("rbf: non-finite value in the targets");

  const int n_in = static_cast<int>(centers.rows());
  const int d = static_cast<int>(centers.cols());
  const int m = static_cast<int>(targets.cols());
  Eigen::MatrixXd xc = centers.cast<double>();
  if (options.normalize_input) {
    for (int i = 0; i < xc.rows(); ++i) {
      const double nrm = xc.row(i).norm();
      if (nrm > kMinNorm) xc.row(i) /= nrm;
    }
  }
  const Eigen::MatrixXd yc = targets.cast<double>();

  // Merge near-duplicates (greedy, in input order): each example joins the
  // first kept centre within the tolerance; targets are averaged.
  double diameter = 0;
  for (int i = 0; i < n_in; ++i) {
    for (int j = i + 1; j < n_in; ++j) diameter = std::max(diameter, (xc.row(i) - xc.row(j)).norm());
  }
  const double merge_dist = options.merge_tolerance * diameter;
  std::vector<int> owner(n_in, -1);
  std::vector<int> kept;
  for (int i = 0; i < n_in; ++i) {
    for (int k : kept) {
      if ((xc.row(i) - xc.row(k)).norm() <= merge_dist) {
        owner[i] = k;
        break;
      }
    }
    if (owner[i] < 0) {
      owner[i] = i;
      kept.push_back(i);
    }
  }
  const int n = static_cast<int>(kept.size());
  Eigen::MatrixXd x(n, d), y = Eigen::MatrixXd::Zero(n, m);
  std::vector<int> count(n, 0);
  for (int a = 0; a < n; ++a) x.row(a) = xc.row(kept[a]);
  for (int i = 0; i < n_in; ++i) {
    const int a = static_cast<int>(std::find(kept.begin(), kept.end(), owner[i]) - kept.begin());
    y.row(a) += yc.row(i);
    ++count[a];
  }
  for (int a = 0; a < n; ++a) y.row(a) /= count[a];

  Rbf rbf;
  rbf.options_ = options;
  rbf.input_dim_ = d;
  rbf.output_dim_ = m;
  rbf.merged_ = n_in - n;
  rbf.centers_ = x.cast<float>();

  if (n == 1 && !options.affine) {
    // One distinct example: eq. 1 alone cannot represent a constant (for
    // the linear ramp g(0) = 0), so the model becomes the constant target.
    rbf.options_.affine = true;
    rbf.weights_ = RowMatrixXf::Zero(1, m);
    rbf.affine_ = RowMatrixXf::Zero(d + 1, m);
    rbf.affine_.row(0) = y.row(0).cast<float>();
    rbf.rank_ = 1;
    return rbf;
  }

  const int p = options.affine ? d + 1 : 0;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n + p, n + p);
  const double width = options.width;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      a(i, j) = KernelValue<double>(options.kernel, width, (x.row(i) - x.row(j)).norm());
    }
    a(i, i) += RidgeSign(options.kernel) * options.ridge;
  }
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n + p, m);
  b.topRows(n) = y;
  if (p > 0) {
    for (int i = 0; i < n; ++i) {
      a(i, n) = 1;
      a(n, i) = 1;
      for (int k = 0; k < d; ++k) {
        a(i, n + 1 + k) = x(i, k);
        a(n + 1 + k, i) = x(i, k);
      }
    }
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const double smax = svd.singularValues().size() ? svd.singularValues()(0) : 0.0;
  if (!(smax > 0) || !std::isfinite(smax)) {
    // Φ is all zeros only if every kernel value vanishes (e.g. a Gaussian
    // far narrower than the spacing with ridge 0): nothing to invert.
    return InvalidArgument("rbf: the interpolation matrix is zero (kernel width too small?)");
  }
  svd.setThreshold(std::max(options.rcond, Eigen::NumTraits<double>::epsilon() * (n + p)));
  rbf.rank_ = static_cast<int>(svd.rank());
  const Eigen::MatrixXd sol = svd.solve(b);
  if (!sol.allFinite()) return Internal("rbf: pseudo-inverse produced non-finite weights");
  rbf.weights_ = sol.topRows(n).cast<float>();
  if (p > 0) rbf.affine_ = sol.bottomRows(p).cast<float>();
  if (!rbf.weights_.allFinite() || !rbf.affine_.allFinite()) {
    return InvalidArgument("rbf: weights overflow single precision (ill-posed example set)");
  }
  return rbf;
}

StatusOr<Rbf> Rbf::FromParts(const RbfOptions& options, const RowMatrixXf& centers,
                             const RowMatrixXf& weights, const RowMatrixXf& affine_weights) {
  MIMIC_RETURN_IF_ERROR(CheckOptions(options));
  if (centers.rows() == 0 || centers.cols() == 0) return InvalidArgument("rbf: no centres");
  if (weights.rows() != centers.rows() || weights.cols() == 0) {
    return InvalidArgument("rbf: weights must be " + std::to_string(centers.rows()) +
                           " × outputs, got " + std::to_string(weights.rows()) + " × " +
                           std::to_string(weights.cols()));
  }
  if (options.affine) {
    if (affine_weights.rows() != centers.cols() + 1 || affine_weights.cols() != weights.cols()) {
      return InvalidArgument("rbf: affine weights must be (input_dim + 1) × outputs");
    }
  } else if (affine_weights.size() != 0) {
    return InvalidArgument("rbf: affine weights given but the affine term is off");
  }
  if (!centers.allFinite() || !weights.allFinite() || !affine_weights.allFinite()) {
    return InvalidArgument("rbf: non-finite value in the stored model");
  }
  if (options.normalize_input && centers.cols() > kMaxNormalizedDim) {
    return InvalidArgument("rbf: input normalisation supports at most " +
                           std::to_string(kMaxNormalizedDim) + " dimensions");
  }
  Rbf rbf;
  rbf.options_ = options;
  rbf.input_dim_ = static_cast<int>(centers.cols());
  rbf.output_dim_ = static_cast<int>(weights.cols());
  rbf.centers_ = centers;
  rbf.weights_ = weights;
  rbf.affine_ = affine_weights;
  rbf.rank_ = static_cast<int>(centers.rows()) + (options.affine ? rbf.input_dim_ + 1 : 0);
  return rbf;
}

void Rbf::EvaluateUnchecked(const float* x_in, float* y) const {
  const int n = static_cast<int>(centers_.rows());
  const int d = input_dim_;
  const int m = output_dim_;
  // Normalising needs a copy; the stack buffer keeps this allocation-free
  // for the sizes profiles allow (≤ 64 views).
  float buf[kMaxNormalizedDim];
  const float* x = x_in;
  if (options_.normalize_input && d <= kMaxNormalizedDim) {
    const float nrm = Eigen::Map<const Eigen::VectorXf>(x_in, d).norm();
    const float inv = nrm > kMinNorm ? 1.0f / nrm : 1.0f;
    for (int k = 0; k < d; ++k) buf[k] = x_in[k] * inv;
    x = buf;
  }
  Eigen::Map<const Eigen::VectorXf> xv(x, d);
  Eigen::Map<Eigen::VectorXf> yv(y, m);
  yv.setZero();
  for (int i = 0; i < n; ++i) {
    const float r = (centers_.row(i).transpose() - xv).norm();
    yv.noalias() += Kernel(r) * weights_.row(i).transpose();
  }
  if (options_.affine) {
    yv.noalias() += affine_.row(0).transpose();
    yv.noalias() += affine_.bottomRows(d).transpose() * xv;
  }
}

Status Rbf::Evaluate(const Eigen::Ref<const Eigen::VectorXf>& x,
                     Eigen::Ref<Eigen::VectorXf> y) const {
  if (!fitted()) return InvalidArgument("rbf: not fitted");
  if (x.size() != input_dim_) {
    return InvalidArgument("rbf: input has " + std::to_string(x.size()) + " scores, expected " +
                           std::to_string(input_dim_));
  }
  if (y.size() != output_dim_) {
    return InvalidArgument("rbf: output has room for " + std::to_string(y.size()) +
                           " values, expected " + std::to_string(output_dim_));
  }
  if (!x.allFinite()) return InvalidArgument("rbf: non-finite input score");
  EvaluateUnchecked(x.data(), y.data());
  return Status::Ok();
}

StatusOr<Eigen::VectorXf> Rbf::Evaluate(const Eigen::Ref<const Eigen::VectorXf>& x) const {
  Eigen::VectorXf y(output_dim_);
  MIMIC_RETURN_IF_ERROR(Evaluate(x, y));
  return y;
}

}  // namespace mimic
