#include "sender/calib/landmark_teacher.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "sender/calib/bounded_lsq.h"

namespace mimic {
namespace {

using Points2 = Eigen::Matrix<double, 2, kNumModelLandmarks>;
using Points3 = Eigen::Matrix<double, 3, kNumModelLandmarks>;

struct Pose {
  double log_s = 0, roll = 0, yaw = 0, pitch = 0;
  Eigen::Vector2d t = Eigen::Vector2d::Zero();
};

// Π · R: the first two rows of the posed rotation, image y down.
Eigen::Matrix<double, 2, 3> ProjectedRotation(const Pose& p) {
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(-p.roll, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(p.pitch, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  Eigen::Matrix<double, 2, 3> pr;
  pr.row(0) = r.row(0);
  pr.row(1) = -r.row(1);
  return pr;
}

Points2 Project(const Pose& p, const Points3& model) {
  return (std::exp(p.log_s) * ProjectedRotation(p) * model).colwise() + p.t;
}

// Similarity (Umeyama 1991) taking `from` onto `to` over the weighted
// columns: to ≈ s · Q · from + t. Returns s, the rotation angle, t.
struct Similarity {
  double s = 1, angle = 0;
  Eigen::Vector2d t = Eigen::Vector2d::Zero();
};
Similarity FitSimilarity(const Points2& from, const Points2& to,
                         const Eigen::Matrix<double, 1, kNumModelLandmarks>& w) {
  const double wsum = w.sum();
  const Eigen::Vector2d mf = (from.array().rowwise() * w.array()).rowwise().sum() / wsum;
  const Eigen::Vector2d mt = (to.array().rowwise() * w.array()).rowwise().sum() / wsum;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  double var = 0;
  for (int k = 0; k < kNumModelLandmarks; ++k) {
    if (w(k) <= 0) continue;
    const Eigen::Vector2d a = from.col(k) - mf, b = to.col(k) - mt;
    cov += w(k) * b * a.transpose();
    var += w(k) * a.squaredNorm();
  }
  Similarity sim;
  // For a 2-D rotation the optimum angle is atan2 of the antisymmetric and
  // symmetric parts of the cross-covariance.
  sim.angle = std::atan2(cov(1, 0) - cov(0, 1), cov(0, 0) + cov(1, 1));
  const double proj =
      std::cos(sim.angle) * (cov(0, 0) + cov(1, 1)) + std::sin(sim.angle) * (cov(1, 0) - cov(0, 1));
  sim.s = var > 0 ? proj / var : 1;
  const Eigen::Matrix2d q = Eigen::Rotation2Dd(sim.angle).toRotationMatrix();
  sim.t = mt - sim.s * q * mf;
  return sim;
}

// How much of a control a person's resting face may show relative to the
// model's: lips may not rest apart, lids not more than a third closed.
double MaxNeutralActivation(int control) {
  switch (control) {
    case kJawOpen:
      return 0.1;
    case kUpperEyelidL:
    case kUpperEyelidR:
      return 0.35;
    default:
      return 0.5;
  }
}

bool IsRotation(int control) {
  return control == kJawOpen || control == kUpperEyelidL || control == kUpperEyelidR;
}

double Median(std::vector<double>& v) {
  if (v.empty()) return 0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  return v[mid];
}

}  // namespace

LandmarkTeacher::LandmarkTeacher(LandmarkBasis basis, const TeacherOptions& options)
    : basis_(std::move(basis)), options_(options) {
  identity_.setZero();
  field_scale_.fill(1.0);
  // The jaw line is the face's silhouette except at the chin: out of the fit.
  for (int k = 0; k < kNumModelLandmarks; ++k) {
    weight_(k) = k <= 16 ? (k >= 6 && k <= 10 ? 0.5 : 0.0) : 1.0;
  }
}

TeacherIdentity LandmarkTeacher::person() const {
  TeacherIdentity p;
  p.delta = identity_;
  p.usual_yaw = usual_yaw_;
  p.usual_pitch = usual_pitch_;
  p.field_scale = field_scale_;
  return p;
}

Status LandmarkTeacher::SetPerson(const TeacherIdentity& p) {
  if (!p.delta.allFinite() || p.delta.cwiseAbs().maxCoeff() > 50.0) {
    return InvalidArgument("teacher identity: face shape offsets must be finite and within 50 mm");
  }
  if (!(std::abs(p.usual_yaw) <= 1.0 && std::abs(p.usual_pitch) <= 1.0)) {
    return InvalidArgument("teacher identity: usual yaw and pitch must be within 1 rad");
  }
  for (const double f : p.field_scale) {
    if (!(f >= 0.0 && f <= 1.0)) {
      return InvalidArgument("teacher identity: field shares must be in [0, 1]");
    }
  }
  identity_ = p.delta;
  usual_yaw_ = p.usual_yaw;
  usual_pitch_ = p.usual_pitch;
  field_scale_ = p.field_scale;
  return Status::Ok();
}

TeacherFit LandmarkTeacher::Fit(const Landmarks& observed) const {
  Points2 q;
  for (int k = 0; k < kNumModelLandmarks; ++k) q.col(k) = observed.p[k].cast<double>();
  const Points3 shape = basis_.rest + identity_;

  // Start: a similarity on the rigid points (nose, eye corners), frontal.
  Eigen::Matrix<double, 1, kNumModelLandmarks> rigid =
      Eigen::Matrix<double, 1, kNumModelLandmarks>::Zero();
  for (int k : {27, 28, 29, 30, 31, 33, 35, 36, 39, 42, 45}) rigid(k) = 1;
  Points2 frontal;
  frontal.row(0) = shape.row(0);
  frontal.row(1) = -shape.row(1);
  const Similarity init = FitSimilarity(frontal, q, rigid);
  Pose pose;
  pose.log_s = std::log(std::max(init.s, 1e-6));
  pose.roll = init.angle;
  pose.t = init.t;

  Eigen::VectorXd a = Eigen::VectorXd::Zero(kNumMuscles);
  Eigen::VectorXd lo(kNumMuscles), hi(kNumMuscles);
  for (int j = 0; j < kNumMuscles; ++j) {
    lo(j) = Info(j).min;
    hi(j) = Info(j).max;
  }
  hi(kOrbicularisOculiL) = hi(kOrbicularisOculiR) = 0;
  hi(kRisoriusL) = hi(kRisoriusR) = 0;
  hi(kLevatorLabiiAlaequeNasiL) = hi(kLevatorLabiiAlaequeNasiR) = 0;
  hi(kDepressorLabiiInferioris) = 0;
  const Eigen::Array<double, 1, kNumModelLandmarks> sw = weight_.array().sqrt();
  auto posed_shape = [&](const Eigen::VectorXd& act) {
    Points3 p = shape;
    for (int j = 0; j < kNumMuscles; ++j) {
      if (act(j) != 0) p += act(j) * field_scale_[j] * basis_.field[j];
    }
    return p;
  };
  auto residual = [&](const Pose& p, const Points3& model) {
    const Points2 e = (Project(p, model) - q).array().rowwise() * sw;
    return Eigen::Map<const Eigen::VectorXd>(e.data(), e.size()).eval();
  };

  // Gauss-Newton on pose and activations together: each step is the
  // bounded least-squares solution of the linearised problem (the
  // activations' steps keep them in range, the pose's are free). The
  // pose's columns are forward differences; the activations' are exact,
  // the model being linear in them. Residuals are in mm (divided by the
  // scale) so the damping does not depend on the image size.
  constexpr int kPose = 6;
  constexpr int kParams = kPose + kNumMuscles;
  Eigen::VectorXd plo(kParams), phi(kParams);
  plo.head<kPose>().setConstant(-1e6);
  phi.head<kPose>().setConstant(1e6);
  for (int iteration = 0; iteration < options_.rounds; ++iteration) {
    const double s = std::exp(pose.log_s);
    const Points3 model = posed_shape(a);
    const Eigen::VectorXd e0 = residual(pose, model) / s;
    Eigen::MatrixXd jac(e0.size(), kParams);
    for (int d = 0; d < kPose; ++d) {
      Pose p = pose;
      const double h = d >= 4 ? 1e-2 : 1e-5;
      switch (d) {
        case 0:
          p.log_s += h;
          break;
        case 1:
          p.roll += h;
          break;
        case 2:
          p.yaw += h;
          break;
        case 3:
          p.pitch += h;
          break;
        default:
          p.t(d - 4) += h;
          break;
      }
      jac.col(d) = (residual(p, model) / s - e0) / h;
    }
    const Eigen::Matrix<double, 2, 3> pr = ProjectedRotation(pose);
    for (int j = 0; j < kNumMuscles; ++j) {
      Points2 col = field_scale_[j] * (pr * basis_.field[j]);
      col.array().rowwise() *= sw;
      jac.col(kPose + j) = Eigen::Map<const Eigen::VectorXd>(col.data(), col.size());
    }
    for (int j = 0; j < kNumMuscles; ++j) {
      plo(kPose + j) = lo(j) - a(j);
      phi(kPose + j) = hi(j) - a(j);
    }
    BoundedLsqOptions lsq;
    lsq.ridge = options_.ridge;
    // A Gauss-Newton step need not be exact; the next one corrects it.
    lsq.max_iterations = 300;
    lsq.tolerance = 1e-6;
    StatusOr<BoundedLsqResult> solved = SolveBoundedLsq(jac, -e0, plo, phi, lsq);
    if (!solved.ok() || !solved->a.allFinite()) break;
    const Eigen::VectorXd& step = solved->a;
    pose.log_s += step(0);
    pose.roll = std::clamp(pose.roll + step(1), -1.0, 1.0);
    pose.yaw = std::clamp(pose.yaw + step(2), -0.9, 0.9);
    pose.pitch = std::clamp(pose.pitch + step(3), -0.9, 0.9);
    pose.t += step.segment<2>(4);
    a = (a + step.tail(kNumMuscles)).cwiseMax(lo).cwiseMin(hi);
    if (step.norm() < 1e-6) break;
  }

  TeacherFit fit;
  for (int j = 0; j < kNumMuscles; ++j) fit.y[j] = static_cast<float>(a(j));
  fit.y[kHeadRoll] = static_cast<float>(pose.roll);
  fit.y[kHeadYaw] = static_cast<float>(pose.yaw - usual_yaw_);
  fit.y[kHeadPitch] = static_cast<float>(pose.pitch - usual_pitch_);
  fit.y = ClampToRange(fit.y);
  fit.scale_px_per_mm = std::exp(pose.log_s);
  fit.translation_px = pose.t;
  const Eigen::VectorXd e = residual(pose, posed_shape(a));
  fit.rms_px = std::sqrt(e.squaredNorm() / weight_.sum());
  fit.iod_px = (q.col(36) - q.col(45)).norm();
  fit.trusted = std::isfinite(fit.rms_px) && fit.iod_px > 0 &&
                fit.rms_px <= options_.max_rms_iod * fit.iod_px;
  return fit;
}

std::vector<TeacherFit> LandmarkTeacher::FitIdentity(
    const std::vector<std::optional<Landmarks>>& frames) {
  identity_.setZero();
  field_scale_.fill(1.0);
  usual_yaw_ = usual_pitch_ = 0;
  std::vector<TeacherFit> fits(frames.size());
  for (int round = 0; round <= options_.identity_rounds; ++round) {
    std::array<std::vector<double>, 2 * kNumModelLandmarks> unexplained;
    for (size_t f = 0; f < frames.size(); ++f) {
      if (!frames[f]) {
        fits[f] = TeacherFit{};
        continue;
      }
      fits[f] = Fit(*frames[f]);
      if (round == options_.identity_rounds || !fits[f].trusted) continue;
      // What the fitted model leaves unexplained, back in the head frame's
      // x, y: (Π Rz(−roll)) restricted to x, y is a reflection, its own
      // inverse (yaw and pitch are small for the identity's purposes).
      const TeacherFit& fit = fits[f];
      Pose pose;
      pose.log_s = std::log(fit.scale_px_per_mm);
      pose.roll = fit.y[kHeadRoll];
      pose.yaw = fit.y[kHeadYaw] + usual_yaw_;
      pose.pitch = fit.y[kHeadPitch] + usual_pitch_;
      pose.t = fit.translation_px;
      Points3 model = basis_.rest + identity_;
      for (int j = 0; j < kNumMuscles; ++j) {
        model += double(fit.y[j]) * field_scale_[j] * basis_.field[j];
      }
      const Points2 u = Project(pose, model);
      const double c = std::cos(pose.roll), s = std::sin(pose.roll);
      Eigen::Matrix2d reflect;
      reflect << c, s, s, -c;
      for (int k = 0; k < kNumModelLandmarks; ++k) {
        const Eigen::Vector2d e =
            reflect * (frames[f]->p[k].cast<double>() - u.col(k)) / fit.scale_px_per_mm;
        unexplained[2 * k].push_back(e.x());
        unexplained[2 * k + 1].push_back(e.y());
      }
    }
    if (round == options_.identity_rounds) break;
    if (unexplained[0].empty()) break;
    // The person's usual head pose is their straight ahead; the depth of
    // their features (which δ, in x and y only, cannot hold) shows as a
    // constant yaw and pitch here too.
    std::vector<double> yaws, pitches;
    for (const TeacherFit& fit : fits) {
      if (!fit.trusted) continue;
      yaws.push_back(fit.y[kHeadYaw] + usual_yaw_);
      pitches.push_back(fit.y[kHeadPitch] + usual_pitch_);
    }
    usual_yaw_ = Median(yaws);
    usual_pitch_ = Median(pitches);
    for (int k = 0; k < kNumModelLandmarks; ++k) {
      identity_(0, k) += Median(unexplained[2 * k]);
      identity_(1, k) += Median(unexplained[2 * k + 1]);
    }
    // A person's neutral is where the activations rest: the frames whose
    // fitted expression moves the landmarks least (Σ_j a_j |D_j|, the
    // lowest tenth) are their neutral face, and what each control holds
    // there is the face's shape, not an expression. Chosen jointly, not per
    // control: for antagonists (orbicularis oris narrows the mouth that
    // zygomatic widens) a control's own low percentile comes from the other
    // expression's frames (a narrow-mouthed person who smiles often reads 0
    // there) and would leave their neutral mouth read as pursed. Bounded,
    // so a calibration spent with the eyes shut or the mouth open cannot
    // make that the neutral face.
    std::array<double, kNumMuscles> reach;  // landmark motion (mm) at activation 1
    for (int j = 0; j < kNumMuscles; ++j) reach[j] = field_scale_[j] * basis_.field[j].norm();
    std::vector<std::pair<double, size_t>> moved;
    for (size_t f = 0; f < fits.size(); ++f) {
      if (!fits[f].trusted) continue;
      double m = 0;
      for (int j = 0; j < kNumMuscles; ++j) m += fits[f].y[j] * reach[j];
      moved.emplace_back(m, f);
    }
    if (moved.size() >= 10) {
      const size_t n = std::max<size_t>(5, moved.size() / 10);
      std::nth_element(moved.begin(), moved.begin() + (n - 1), moved.end());
      for (int j = 0; j < kNumMuscles; ++j) {
        std::vector<double> held;
        for (size_t i = 0; i < n; ++i) held.push_back(fits[moved[i].second].y[j]);
        const double absorbed = std::min(Median(held), MaxNeutralActivation(j));
        if (absorbed <= 0) continue;
        identity_ += absorbed * field_scale_[j] * basis_.field[j];
        // A rotation (jaw, lids) has an end: fully closed is fully closed
        // for this person too, so what is left of the range spans the rest.
        if (IsRotation(j)) field_scale_[j] *= 1 - absorbed;
      }
    }
    // Keep only the shape: the similarity part belongs to the pose.
    Points2 rest_xy = basis_.rest.topRows<2>();
    Points2 person_xy = rest_xy + identity_.topRows<2>();
    const Similarity sim = FitSimilarity(person_xy, rest_xy, weight_);
    const Eigen::Matrix2d q = Eigen::Rotation2Dd(sim.angle).toRotationMatrix();
    const Points2 aligned = ((sim.s * q) * person_xy).colwise() + sim.t;
    identity_.topRows<2>() = aligned - rest_xy;
  }
  return fits;
}

}  // namespace mimic
