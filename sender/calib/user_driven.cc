#include "sender/calib/user_driven.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace mimic {
namespace {

bool VisibleSample(const FaceMesh& mesh, size_t i) {
  switch (mesh.materials[i]) {
    case Material::kSclera:
    case Material::kIris:
    case Material::kPupil:
    case Material::kTeeth:
    case Material::kMouthInterior:
      return false;
    default:
      break;
  }
  return mesh.normals[i].z() > 0.3f;
}

Eigen::Vector2f SampleFlow(const cv::Mat& flow, const Eigen::Vector2f& p) {
  const float x = std::clamp(p.x(), 0.0f, static_cast<float>(flow.cols - 1) - 1e-3f);
  const float y = std::clamp(p.y(), 0.0f, static_cast<float>(flow.rows - 1) - 1e-3f);
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const int x1 = std::min(x0 + 1, flow.cols - 1), y1 = std::min(y0 + 1, flow.rows - 1);
  const float fx = x - x0, fy = y - y0;
  const auto at = [&](int yy, int xx) {
    const cv::Vec2f v = flow.at<cv::Vec2f>(yy, xx);
    return Eigen::Vector2f(v[0], v[1]);
  };
  return (1 - fy) * ((1 - fx) * at(y0, x0) + fx * at(y0, x1)) +
         fy * ((1 - fx) * at(y1, x0) + fx * at(y1, x1));
}

}  // namespace

MuscleFields MuscleFieldsFromModel(const FaceModel& model) {
  MuscleFields f;
  f.rest = model.rest_mesh();
  for (int j = 0; j < kNumMuscles; ++j) f.displacement[j] = model.MuscleDisplacementField(j);
  return f;
}

StatusOr<ModelProjection> AlignOnEyes(const FaceMesh& rest, const Eigen::Vector2f& image_left_eye,
                                      const Eigen::Vector2f& image_right_eye) {
  Eigen::Vector2d left = Eigen::Vector2d::Zero(), right = Eigen::Vector2d::Zero();
  int nl = 0, nr = 0;
  for (size_t i = 0; i < rest.vertex_count(); ++i) {
    if (rest.materials[i] != Material::kIris && rest.materials[i] != Material::kPupil) continue;
    const Eigen::Vector2d p(rest.positions[i].x(), rest.positions[i].y());
    if (p.x() > 0) {
      left += p;
      ++nl;
    } else {
      right += p;
      ++nr;
    }
  }
  if (nl == 0 || nr == 0) return InvalidArgument("face mesh has no iris vertices to align on");
  left /= nl;
  right /= nr;
  const double model_iod = (left - right).norm();
  const double image_iod = (image_left_eye - image_right_eye).norm();
  if (!(model_iod > 1) || !(image_iod > 1)) {
    return InvalidArgument("eye positions too close to align the face model");
  }
  ModelProjection p;
  p.model_origin = (0.5 * (left + right)).cast<float>();
  p.image_origin = 0.5f * (image_left_eye + image_right_eye);
  p.px_per_mm = static_cast<float>(image_iod / model_iod);
  return p;
}

MuscleBasis ProjectMuscleFields(const MuscleFields& fields, const ModelProjection& proj) {
  MuscleBasis basis;
  const FaceMesh& rest = fields.rest;
  std::vector<size_t> used;
  for (size_t i = 0; i < rest.vertex_count(); ++i) {
    if (!VisibleSample(rest, i)) continue;
    const Eigen::Vector3f& q = rest.positions[i];
    basis.points.push_back(proj.image_origin +
                           proj.px_per_mm * Eigen::Vector2f(q.x() - proj.model_origin.x(),
                                                            -(q.y() - proj.model_origin.y())));
    used.push_back(i);
  }
  basis.fields = Eigen::MatrixXd::Zero(2 * static_cast<int>(used.size()), kNumMuscles);
  for (int j = 0; j < kNumMuscles; ++j) {
    const auto& d = fields.displacement[j];
    if (d.size() != rest.vertex_count()) continue;
    for (size_t k = 0; k < used.size(); ++k) {
      const Eigen::Vector3f& v = d[used[k]];
      basis.fields(2 * k, j) = proj.px_per_mm * v.x();
      basis.fields(2 * k + 1, j) = -proj.px_per_mm * v.y();
    }
  }
  return basis;
}

cv::Mat CanonicalFace(const cv::Mat& grey, const RegionTransform& face, cv::Size size) {
  // Canonical point u maps to image p = t + s R (u − c); warpAffine with
  // WARP_INVERSE_MAP takes exactly this canonical→image matrix.
  const float c = std::cos(face.roll) * face.scale, s = std::sin(face.roll) * face.scale;
  const float cx = 0.5f * (size.width - 1), cy = 0.5f * (size.height - 1);
  cv::Matx23f m(c, -s, face.tx - (c * cx - s * cy), s, c, face.ty - (s * cx + c * cy));
  cv::Mat out;
  cv::warpAffine(grey, out, m, size, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                 cv::BORDER_REPLICATE);
  return out;
}

cv::Mat DenseFlow(const cv::Mat& from, const cv::Mat& to) {
  // DIS (Kroeger et al., ECCV 2016) with small, dense patches and its
  // variational refinement: on the rendered actor it reads a closing lid
  // and an opening jaw further than Farneback's smoother field,
  // which bleeds the static skin around a moving part into it.
  cv::Ptr<cv::DISOpticalFlow> dis = cv::DISOpticalFlow::create(cv::DISOpticalFlow::PRESET_MEDIUM);
  dis->setPatchSize(6);
  dis->setPatchStride(2);
  dis->setVariationalRefinementAlpha(5.0f);
  cv::Mat flow;
  dis->calc(from, to, flow);
  return flow;
}

cv::Mat DenseFlowFrom(const cv::Mat& from, const cv::Mat& to, const cv::Mat& initial) {
  MIMIC_CHECK(initial.type() == CV_32FC2 && initial.size() == from.size());
  // OpenCV 4.6's DIS takes no initial flow, so warp instead: w(p) =
  // to(p + g(p)) for the guess g, residual r = DIS(from, w), and since
  // w(p + r) = to(p + r + g(p + r)) ≈ from(p), the flow is
  // f(p) = r(p) + g(p + r(p)) (g bilinear).
  cv::Mat map(initial.size(), CV_32FC2);
  for (int y = 0; y < map.rows; ++y) {
    for (int x = 0; x < map.cols; ++x) {
      const cv::Vec2f g = initial.at<cv::Vec2f>(y, x);
      map.at<cv::Vec2f>(y, x) = cv::Vec2f(x + g[0], y + g[1]);
    }
  }
  cv::Mat warped;
  cv::remap(to, warped, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  cv::Mat flow = DenseFlow(from, warped);
  for (int y = 0; y < flow.rows; ++y) {
    for (int x = 0; x < flow.cols; ++x) {
      cv::Vec2f& r = flow.at<cv::Vec2f>(y, x);
      const Eigen::Vector2f g = SampleFlow(initial, Eigen::Vector2f(x + r[0], y + r[1]));
      r += cv::Vec2f(g.x(), g.y());
    }
  }
  return flow;
}

cv::Mat PredictedFlow(const MuscleBasis& basis, const std::vector<int>& outputs,
                      const Eigen::VectorXf& a, cv::Size size, bool backward, float sigma_px) {
  MIMIC_CHECK(a.size() == static_cast<int>(outputs.size()));
  cv::Mat sum(size, CV_32FC2, cv::Scalar(0, 0)), weight(size, CV_32F, cv::Scalar(0));
  for (size_t i = 0; i < basis.points.size(); ++i) {
    Eigen::Vector2f d = Eigen::Vector2f::Zero();
    for (size_t j = 0; j < outputs.size(); ++j) {
      d.x() += static_cast<float>(basis.fields(2 * i, outputs[j])) * a(static_cast<int>(j));
      d.y() += static_cast<float>(basis.fields(2 * i + 1, outputs[j])) * a(static_cast<int>(j));
    }
    Eigen::Vector2f p = basis.points[i];
    if (backward) {
      p += d;
      d = -d;
    }
    if (!(p.x() >= 0 && p.y() >= 0 && p.x() < size.width - 1 && p.y() < size.height - 1)) continue;
    const int x0 = static_cast<int>(p.x()), y0 = static_cast<int>(p.y());
    const float fx = p.x() - x0, fy = p.y() - y0;
    const float w[4] = {(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy};
    const int xs[4] = {x0, x0 + 1, x0, x0 + 1}, ys[4] = {y0, y0, y0 + 1, y0 + 1};
    for (int k = 0; k < 4; ++k) {
      cv::Vec2f& s = sum.at<cv::Vec2f>(ys[k], xs[k]);
      s[0] += w[k] * d.x();
      s[1] += w[k] * d.y();
      weight.at<float>(ys[k], xs[k]) += w[k];
    }
  }
  cv::GaussianBlur(sum, sum, cv::Size(), sigma_px);
  cv::GaussianBlur(weight, weight, cv::Size(), sigma_px);
  // Below this the nearest points are several sigma away: leave it zero.
  constexpr float kMinWeight = 1e-3f;
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const float w = weight.at<float>(y, x);
      cv::Vec2f& s = sum.at<cv::Vec2f>(y, x);
      s = w > kMinWeight ? s / w : cv::Vec2f(0, 0);
    }
  }
  return sum;
}

cv::Mat ConsistentFlow(const cv::Mat& forward, const cv::Mat& backward,
                       const ConsistencyOptions& options) {
  MIMIC_CHECK(forward.type() == CV_32FC2 && backward.type() == CV_32FC2 &&
              forward.size() == backward.size());
  cv::Mat out = forward.clone();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int y = 0; y < forward.rows; ++y) {
    for (int x = 0; x < forward.cols; ++x) {
      const cv::Vec2f fv = forward.at<cv::Vec2f>(y, x);
      const Eigen::Vector2f f(fv[0], fv[1]);
      const Eigen::Vector2f q = Eigen::Vector2f(static_cast<float>(x), static_cast<float>(y)) + f;
      bool ok = f.allFinite() && q.x() >= 0 && q.y() >= 0 && q.x() <= forward.cols - 1 &&
                q.y() <= forward.rows - 1;
      if (ok) {
        const Eigen::Vector2f b = SampleFlow(backward, q);
        ok = b.allFinite() && (f + b).squaredNorm() <=
                                  options.alpha * (f.squaredNorm() + b.squaredNorm()) + options.beta;
      }
      if (!ok) out.at<cv::Vec2f>(y, x) = cv::Vec2f(nan, nan);
    }
  }
  return out;
}

StatusOr<Eigen::VectorXf> FitActivations(const MuscleBasis& basis, const cv::Mat& flow,
                                         const cv::Rect2f& window, const std::vector<int>& outputs,
                                         const FitOptions& options) {
  if (flow.empty() || flow.type() != CV_32FC2) return InvalidArgument("fit: flow must be CV_32FC2");
  if (outputs.empty()) return InvalidArgument("fit: no controls to fit");
  for (int o : outputs) {
    if (o < 0 || o >= kNumMuscles) return InvalidArgument("fit: output is not a face control");
  }
  std::vector<int> inside;
  std::vector<Eigen::Vector2f> observed;
  for (size_t i = 0; i < basis.points.size(); ++i) {
    const Eigen::Vector2f& p = basis.points[i];
    if (window.contains(cv::Point2f(p.x(), p.y())) && p.x() >= 0 && p.y() >= 0 &&
        p.x() <= flow.cols - 1 && p.y() <= flow.rows - 1) {
      const Eigen::Vector2f f = SampleFlow(flow, p);
      if (!f.allFinite()) continue;
      inside.push_back(static_cast<int>(i));
      observed.push_back(f);
    }
  }
  if (static_cast<int>(inside.size()) < options.min_points) {
    // The flow the video gave is too sparse here (the checked flow drops
    // what it cannot follow): the input's failure, not the caller's.
    return UnusableInput("fit: only " + std::to_string(inside.size()) +
                           " model points inside the region window");
  }
  const int m = static_cast<int>(outputs.size());
  Eigen::MatrixXd A(2 * inside.size(), m);
  Eigen::VectorXd b(2 * inside.size());
  for (size_t k = 0; k < inside.size(); ++k) {
    const int i = inside[k];
    const Eigen::Vector2f& f = observed[k];
    b(2 * k) = f.x();
    b(2 * k + 1) = f.y();
    for (int j = 0; j < m; ++j) {
      A(2 * k, j) = basis.fields(2 * i, outputs[j]);
      A(2 * k + 1, j) = basis.fields(2 * i + 1, outputs[j]);
    }
  }
  Eigen::VectorXd lo(m), hi(m);
  for (int j = 0; j < m; ++j) {
    lo(j) = Info(outputs[j]).min;
    hi(j) = Info(outputs[j]).max;
  }
  MIMIC_ASSIGN_OR_RETURN(BoundedLsqResult r, SolveBoundedLsq(A, b, lo, hi, options.lsq));
  return r.a.cast<float>().eval();
}

}  // namespace mimic
