#include "receiver/avatar/blendshape_map.h"

#include <algorithm>
#include <cmath>

#include "common/base/status.h"

namespace mimic {
namespace {

constexpr float kMovedMm = 0.1f;  // a vertex "moves" above this
constexpr int kSweeps = 2000;
constexpr double kConverged = 1e-10;
// Without a price on each shape the fit explains a control with a dozen
// small corrections (a raised left brow as browInnerUp plus browDownRight),
// which an avatar shows as twitches elsewhere on the face.
constexpr double kSparsity = 0.1;
constexpr double kExcluded = 1e300;  // a price no shape pays

// Fields as columns of a 3N x n matrix.
Eigen::MatrixXd Columns(const std::vector<DisplacementField>& fields, size_t nv) {
  Eigen::MatrixXd m(3 * nv, fields.size());
  for (size_t k = 0; k < fields.size(); ++k) {
    MIMIC_CHECK(fields[k].size() == nv);
    for (size_t v = 0; v < nv; ++v) {
      for (int a = 0; a < 3; ++a) m(3 * v + a, k) = fields[k][v][a];
    }
  }
  return m;
}

}  // namespace

Eigen::VectorXd BoxLeastSquares(const Eigen::MatrixXd& gram, const Eigen::VectorXd& b,
                                const Eigen::VectorXd& penalty) {
  const int n = static_cast<int>(b.size());
  Eigen::VectorXd w = Eigen::VectorXd::Zero(n);
  for (int sweep = 0; sweep < kSweeps; ++sweep) {
    double change = 0;
    for (int k = 0; k < n; ++k) {
      if (gram(k, k) <= 0) continue;
      const double rest = b[k] - penalty[k] - gram.row(k).dot(w) + gram(k, k) * w[k];
      const double next = std::clamp(rest / gram(k, k), 0.0, 1.0);
      change = std::max(change, std::abs(next - w[k]));
      w[k] = next;
    }
    if (change < kConverged) break;
  }
  return w;
}

void BlendshapeMap::Evaluate(const MotorVector& y, std::vector<float>* out) const {
  Eigen::Matrix<float, kNumMuscles, 1> a = y.head<kNumMuscles>();
  for (int c = 0; c < kNumMuscles; ++c) {
    if (!std::isfinite(a[c])) a[c] = 0.f;
    a[c] = std::clamp(a[c], 0.f, 1.f);
  }
  out->resize(names_.size());
  const Eigen::VectorXf s = weights_ * a;
  for (int k = 0; k < size(); ++k) (*out)[k] = std::clamp(s[k], 0.f, 1.f);
}

BlendshapeMap FitBlendshapeMap(const FaceModel& model, const std::vector<DisplacementField>& basis,
                               const std::vector<std::string_view>& names) {
  MIMIC_CHECK(basis.size() == names.size());
  const size_t nv = model.rest_mesh().vertex_count();
  const int k_count = static_cast<int>(basis.size());
  std::vector<DisplacementField> controls(kNumMuscles);
  for (int c = 0; c < kNumMuscles; ++c) controls[c] = model.MuscleDisplacementField(c);
  const Eigen::MatrixXd b = Columns(basis, nv);
  const Eigen::MatrixXd d = Columns(controls, nv);
  const Eigen::MatrixXd gb = b.transpose() * b;
  const Eigen::MatrixXd gd = d.transpose() * d;
  const Eigen::MatrixXd cross = b.transpose() * d;  // K x 24

  BlendshapeMap map;
  for (auto n : names) map.names_.emplace_back(n);
  map.weights_ = Eigen::MatrixXf::Zero(k_count, kNumMuscles);
  map.residuals_.resize(kNumMuscles);
  for (int c = 0; c < kNumMuscles; ++c) {
    // The L1 price of a shape: it must explain kSparsity of the field's
    // length along itself to be used at all.
    const Eigen::VectorXd penalty = kSparsity * d.col(c).norm() * gb.diagonal().cwiseSqrt();
    const Eigen::VectorXd chosen = BoxLeastSquares(gb, cross.col(c), penalty);
    // The price also shrinks the weights it keeps; refit them without it.
    Eigen::VectorXd off(k_count);
    for (int k = 0; k < k_count; ++k) off[k] = chosen[k] > 0 ? 0.0 : kExcluded;
    const Eigen::VectorXd w = BoxLeastSquares(gb, cross.col(c), off);
    map.weights_.col(c) = w.cast<float>();
    const Eigen::VectorXd fitted = b * w;
    const Eigen::VectorXd r = d.col(c) - fitted;
    ControlResidual& out = map.residuals_[c];
    double sum = 0;
    int moved = 0;
    for (size_t v = 0; v < nv; ++v) {
      const double field = d.col(c).segment<3>(3 * v).norm();
      const double fit = fitted.segment<3>(3 * v).norm();
      const double err = r.segment<3>(3 * v).norm();
      out.field_max_mm = std::max(out.field_max_mm, static_cast<float>(field));
      out.max_mm = std::max(out.max_mm, static_cast<float>(err));
      if (field > kMovedMm || fit > kMovedMm) {
        sum += err;
        ++moved;
      }
    }
    out.mean_mm = moved ? static_cast<float>(sum / moved) : 0.f;
    const double norm2 = d.col(c).squaredNorm();
    out.explained = norm2 > 0 ? static_cast<float>(1.0 - r.squaredNorm() / norm2) : 0.f;
  }
  map.reach_.resize(k_count);
  for (int k = 0; k < k_count; ++k) {
    ShapeReach& out = map.reach_[k];
    for (size_t v = 0; v < nv; ++v) {
      out.shape_max_mm =
          std::max(out.shape_max_mm, static_cast<float>(b.col(k).segment<3>(3 * v).norm()));
    }
    const double norm2 = gb(k, k);
    if (norm2 <= 0) continue;
    const Eigen::VectorXd y =
        BoxLeastSquares(gd, cross.row(k).transpose(), Eigen::VectorXd::Zero(kNumMuscles));
    const double res2 = norm2 - 2 * y.dot(cross.row(k).transpose()) + y.dot(gd * y);
    out.explained = static_cast<float>(std::max(0.0, 1.0 - res2 / norm2));
  }
  return map;
}

BlendshapeMap FitBlendshapeMap(const FaceModel& model, BlendshapeNames names) {
  const std::vector<DisplacementField> arkit = BuildArkitBasis(model.geometry());
  if (names == BlendshapeNames::kArkit) {
    const auto& n = ArkitShapeNames();
    return FitBlendshapeMap(model, arkit, {n.begin(), n.end()});
  }
  const auto& n = VrmPresetNames();
  return FitBlendshapeMap(model, BuildVrmBasis(arkit), {n.begin(), n.end()});
}

}  // namespace mimic
