#include "sender/appearance/shape_fit.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "common/face/face_geometry.h"
#include "sender/appearance/observer_offsets.h"

namespace mimic {
namespace {

// The shape parameters fitted; kConformationParams' others stay at the
// default (docs/appearance.md, "Fitting the shape", has the measurements).
// The eyes' spacing, against the observer table's eye points measured
// where the observer follows the rendered eye, went to 1.15 and 1.11 on
// cap12 and cap13 (1.20 and 1.18 before) and lowered the bench's SSIM
// (0.743 against 0.749) and the far face's eye closure read from outside
// (0.620 against 0.794, the eye moved by each vertex's own offset);
// the eye size went to 1.19-1.20 on cap12 and cap13 (SSIM 0.719); the face
// height traded the face's height against its width (face width 0.80,
// SSIM 0.731); the nose width raised the SSIM a little (0.751) and the
// landmark error too (0.0229 against 0.0225).
constexpr std::array<float Conformation::*, 7> kFitted = {
    &Conformation::face_width, &Conformation::nose_length, &Conformation::mouth_width,
    &Conformation::jaw_size,   &Conformation::jaw_width,   &Conformation::lip_thickness,
    &Conformation::brow_height};
constexpr int kShape = static_cast<int>(kFitted.size());
constexpr int kParams = 6 + kShape;  // log s, roll, yaw, pitch, tx, ty, shape
constexpr float kStep = 0.1f;        // finite-difference step of a shape parameter
constexpr float kMinShape = 0.8f, kMaxShape = 1.2f;
// The linear model is made again about the shape found this many times:
// the landmarks move with the shape less linearly far from the default.
constexpr int kLinearisations = 3;
// Prior weight on (c − 1)², in px² per unit² of the parameter, relative to
// the squared interocular distance: a shape change of 0.1 costs as much as
// one point off by 2 % of the interocular distance (1 % and 4 %: SSIM
// 0.748 and 0.753 against 0.750, e2e eye closure 0.469 and 0.444 against
// 0.476).
constexpr double kPriorIod = 0.02 * 0.02 / (0.1 * 0.1);
constexpr int kRounds = 30;
// Prior on yaw and pitch toward 0, interocular distances of residual per
// radian: the neutral frame was chosen frontal, and without the face's
// height fitted a face longer or shorter than the model's below the eyes is
// explained by pitching the head (cap12: -0.36 rad, the rendered head
// tipped back), which the warp would otherwise have to undo.
constexpr double kPosePriorIod = 3.0;
// The jaw line's points beside the chin lie on the silhouette, where the
// observer's reading of the head follows its shape least closely
// (observer_offsets.h): they count for this much, enough to give the face
// its width.
constexpr double kSilhouetteWeight = 0.5;

using Points3 = Eigen::Matrix<double, 3, kNumModelLandmarks>;

float& ShapeParam(Conformation& c, int j) { return c.*kFitted[j]; }
float ShapeParam(const Conformation& c, int j) { return c.*kFitted[j]; }

Points3 RestLandmarks(const Conformation& c) { return ObservedModelLandmarks(c); }

// The landmarks as a linear function of the shape about `at`.
struct Linear {
  Conformation at;
  Points3 rest;
  std::array<Points3, kShape> d;  // per unit of each parameter
};

Linear Linearise(const Conformation& at) {
  Linear m;
  m.at = at;
  m.rest = RestLandmarks(at);
  for (int j = 0; j < kShape; ++j) {
    Conformation c = at;
    // A step into the range, so the builder does not clamp it.
    const float step = ShapeParam(c, j) + kStep <= kMaxShape ? kStep : -kStep;
    ShapeParam(c, j) += step;
    m.d[j] = (RestLandmarks(c) - m.rest) / step;
  }
  return m;
}

Eigen::Matrix<double, 2, 3> ProjectedRotation(double roll, double yaw, double pitch) {
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(-roll, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  Eigen::Matrix<double, 2, 3> pr;
  pr.row(0) = r.row(0);
  pr.row(1) = -r.row(1);
  return pr;
}

using Params = Eigen::Matrix<double, kParams, 1>;

Eigen::Matrix<double, 2, kNumModelLandmarks> Project(const Linear& m, const Params& x) {
  Points3 r = m.rest;
  for (int j = 0; j < kShape; ++j) r += (x(6 + j) - ShapeParam(m.at, j)) * m.d[j];
  return (std::exp(x(0)) * ProjectedRotation(x(1), x(2), x(3)) * r).colwise() +
         Eigen::Vector2d(x(4), x(5));
}

}  // namespace

Eigen::Matrix<double, 3, kNumModelLandmarks> ObservedModelLandmarks(const Conformation& c) {
  const FaceGeometry g = BuildFaceGeometry(c);
  const ObserverOffsets& o = ModelObserverOffsets();
  Points3 r;
  const auto& points = ModelLandmarkPoints();
  for (int k = 0; k < kNumModelLandmarks; ++k) {
    r.col(k) = AtSurfacePoint(points[k], g.mesh.positions).cast<double>();
    for (int a = 0; a < 2; ++a) {
      double d = o.base[k][a];
      for (int j = 0; j < kNumConformationParams; ++j) {
        d += o.slope[j][k][a] * (c.*kConformationParams[j] - 1.0);
      }
      r(a, k) += d;
    }
  }
  return r;
}

bool ShapeFitUses(int k) { return k >= 0 && k < kNumModelLandmarks; }

double ShapeFitWeight(int k) { return k >= 6 && k <= 10 ? 1.0 : k < 17 ? kSilhouetteWeight : 1.0; }

ShapeFit FitShape(const Landmarks& observed, double initial_roll, double initial_yaw,
                  double initial_pitch) {
  std::vector<int> used;
  for (int k = 0; k < kNumModelLandmarks; ++k) {
    if (ShapeFitUses(k)) used.push_back(k);
  }
  const int n = static_cast<int>(used.size());
  Eigen::VectorXd q(2 * n), wt(2 * n);
  for (int i = 0; i < n; ++i) {
    q.segment<2>(2 * i) = observed.p[used[i]].cast<double>();
    wt.segment<2>(2 * i).setConstant(std::sqrt(ShapeFitWeight(used[i])));
  }
  const double iod = (observed.p[36] - observed.p[45]).cast<double>().norm();

  // Scale and shift from the eye corners and the nose tip at the initial
  // rotation (a least-squares similarity without its rotation).
  Params x = Params::Zero();
  x(1) = initial_roll;
  x(2) = initial_yaw;
  x(3) = initial_pitch;
  x.tail<kShape>().setOnes();
  Linear model = Linearise({});
  {
    const auto unit = Project(model, x);  // s = 1, t = 0
    const int idx[] = {36, 39, 42, 45, 30, 33};
    Eigen::Vector2d mu = Eigen::Vector2d::Zero(), mq = Eigen::Vector2d::Zero();
    for (int k : idx) {
      mu += unit.col(k);
      mq += observed.p[k].cast<double>();
    }
    mu /= 6;
    mq /= 6;
    double num = 0, den = 0;
    for (int k : idx) {
      num += (unit.col(k) - mu).dot(observed.p[k].cast<double>() - mq);
      den += (unit.col(k) - mu).squaredNorm();
    }
    const double s = den > 0 ? std::max(num / den, 1e-3) : 1.0;
    x(0) = std::log(s);
    x.segment<2>(4) = mq - s * mu;
  }

  const double prior = kPriorIod * iod * iod;
  auto residual = [&](const Params& p) {
    const auto u = Project(model, p);
    Eigen::VectorXd e(2 * n + kShape + 2);
    for (int i = 0; i < n; ++i) {
      e.segment<2>(2 * i) = wt.segment<2>(2 * i).cwiseProduct(u.col(used[i]) - q.segment<2>(2 * i));
    }
    e.segment<kShape>(2 * n) = std::sqrt(prior) * (p.tail<kShape>().array() - 1.0).matrix();
    e(2 * n + kShape) = kPosePriorIod * iod * p(2);
    e(2 * n + kShape + 1) = kPosePriorIod * iod * p(3);
    return e;
  };
  double lambda = 1e-3;
  for (int pass = 0; pass < kLinearisations; ++pass) {
    if (pass > 0) {
      Conformation at;
      for (int s = 0; s < kShape; ++s) ShapeParam(at, s) = static_cast<float>(x(6 + s));
      model = Linearise(at);
    }
    Eigen::VectorXd e = residual(x);
    for (int round = 0; round < kRounds; ++round) {
      Eigen::MatrixXd j(e.size(), kParams);
      for (int c = 0; c < kParams; ++c) {
        Params h = x;
        const double step = c == 4 || c == 5 ? 0.1 : 1e-4;
        h(c) += step;
        j.col(c) = (residual(h) - e) / step;
      }
      Eigen::MatrixXd a = j.transpose() * j;
      a.diagonal() *= 1.0 + lambda;
      const Params delta = -a.ldlt().solve(j.transpose() * e);
      Params next = x + delta;
      for (int s = 0; s < kShape; ++s) next(6 + s) = std::clamp(next(6 + s), 0.8, 1.2);
      const Eigen::VectorXd e_next = residual(next);
      if (e_next.squaredNorm() < e.squaredNorm()) {
        x = next;
        e = e_next;
        lambda = std::max(lambda / 3, 1e-6);
        if (delta.norm() < 1e-7) break;
      } else {
        lambda *= 10;
        if (lambda > 1e6) break;
      }
    }
  }

  ShapeFit fit;
  for (int s = 0; s < kShape; ++s) {
    ShapeParam(fit.conformation, s) =
        std::clamp(static_cast<float>(x(6 + s)), kMinShape, kMaxShape);
  }
  fit.scale_px_per_mm = std::exp(x(0));
  fit.roll = x(1);
  fit.yaw = x(2);
  fit.pitch = x(3);
  fit.translation_px = x.segment<2>(4);
  // Projected with the conformation really built, not the linear model.
  const Points3 rest = RestLandmarks(fit.conformation);
  // A Matrix, not `auto`: the expression would refer to the rotation's
  // temporary after it is gone.
  const Eigen::Matrix<double, 2, kNumModelLandmarks> u =
      (fit.scale_px_per_mm * ProjectedRotation(fit.roll, fit.yaw, fit.pitch) * rest).colwise() +
      fit.translation_px;
  double sq = 0;
  for (int k = 0; k < kNumModelLandmarks; ++k) {
    fit.projected[k] = u.col(k);
    if (ShapeFitUses(k)) sq += (u.col(k) - observed.p[k].cast<double>()).squaredNorm();
  }
  fit.rms_px = std::sqrt(sq / n);
  fit.iod_px = iod;
  return fit;
}

}  // namespace mimic
