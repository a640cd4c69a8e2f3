// User-driven calibration (paper §5): the user makes expressions of their
// own choosing, and each view's motor vector Y_i is derived from the image
// motion between the neutral view and that view, explained by the face
// model's muscles — in the spirit of Essa & Pentland's flow-based
// estimation, reduced to one linear fit per view:
//
//   flow(p) ≈ Σ_j a_j D_j(p),   0 ≤ a_j ≤ 1                         (*)
//
// p ranges over sample points inside the region's window (projected rest
// vertices of the face model), flow is dense optical flow from the neutral
// frame to the view's frame (cv::DISOpticalFlow), and D_j(p) is
// muscle j's displacement field: the image displacement of the vertex at p
// when muscle j alone is at unit activation (settled), projected into the
// image. (*) is solved by bounded least squares (bounded_lsq.h) over the
// region's own controls (RegionOutputs).
//
// Frames: both frames are first warped into the face's canonical frame
// (the tracked face transform undone: upright, scale 1, the face window's
// centre at the middle), so rigid head motion does not enter the flow and
// the model needs projecting only once.
//
// Projection (orthographic, after Parke-style alignment on the eyes): the
// model's head frame (mm; +x subject's left = image right, +y up) maps to
// canonical pixels by p = c + k (x − x_e, −(y − y_e)) where (x_e, y_e) is
// the midpoint of the model's eyes, c the midpoint of the tracked eye
// windows, and k = (image interocular distance) / (model interocular
// distance), px/mm.
//
// Units: pixels (canonical frame), mm (model), activations in [0, 1].
// Thread-safety: plain values and pure functions.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "common/base/status.h"
#include "common/face/face_mesh.h"
#include "common/face/face_model.h"
#include "common/motor/motor_set.h"
#include "sender/calib/bounded_lsq.h"
#include "sender/track/perceptual_state.h"

namespace mimic {

// Per-vertex 3-D displacement (mm) of each face control at unit activation,
// settled, relative to the rest mesh. Controls with no field are empty.
struct MuscleFields {
  FaceMesh rest;
  std::array<std::vector<Eigen::Vector3f>, kNumMuscles> displacement;
};

// The fields of the physically based face (FaceModel::MuscleDisplacementField
// for every face control, lids and jaw included) and its rest mesh. Settles
// the tissue once per control: about a second on one core.
MuscleFields MuscleFieldsFromModel(const FaceModel& model);

struct ModelProjection {
  Eigen::Vector2f image_origin{0, 0};  // canonical pixel where model_origin lands
  Eigen::Vector2f model_origin{0, 0};  // mm (x, y) in the head frame
  float px_per_mm = 1;
};

// The model's eye midpoint and interocular distance (mm), from the iris
// vertices of the rest mesh. kInvalidArgument if the mesh has no irises.
StatusOr<ModelProjection> AlignOnEyes(const FaceMesh& rest, const Eigen::Vector2f& image_left_eye,
                                      const Eigen::Vector2f& image_right_eye);

// The displacement fields projected at the visible sample points: skin,
// lip, brow and lid vertices facing the camera (eyeballs, teeth and the
// mouth interior are hidden at rest and left out).
struct MuscleBasis {
  std::vector<Eigen::Vector2f> points;  // canonical pixels
  // 2·points × kNumMuscles: rows 2i, 2i+1 = x, y image displacement (px)
  // of point i per unit activation of each control.
  Eigen::MatrixXd fields;
};
MuscleBasis ProjectMuscleFields(const MuscleFields& fields, const ModelProjection& projection);

// Warps `grey` (CV_8UC1) into the face's canonical frame: an image of
// `size` whose centre is the face centre, upright, at scale 1.
cv::Mat CanonicalFace(const cv::Mat& grey, const RegionTransform& face, cv::Size size);

// Dense flow from `from` to `to` (same size, CV_8UC1), CV_32FC2 in pixels
// (OpenCV's DIS flow, fine patches, variational refinement).
cv::Mat DenseFlow(const cv::Mat& from, const cv::Mat& to);

// The same DIS flow guided by `initial` (CV_32FC2, from's size): `to` is
// warped back by the guess and DIS reads only the residual, which it then
// composes with the guess. DIS's coarse-to-fine patch search loses motion
// larger than its coarsest patch can follow (the chin on a wide-open jaw);
// from a guess near the answer it refines rather than finds it.
cv::Mat DenseFlowFrom(const cv::Mat& from, const cv::Mat& to, const cv::Mat& initial);

// Forward-backward consistency (Sundaram, Brox & Keutzer, ECCV 2010): a
// pixel's forward flow f = F(p) is trusted only if the backward flow at its
// target, b = B(p + f) (bilinear), brings it back:
//
//   |f + b|² ≤ alpha (|f|² + |b|²) + beta                              (†)
//
// Where it fails — a part covered or uncovered (teeth appearing, the mouth
// opening) or an appearance change the flow misreads as motion (a crease
// darkening in place) — the two flows disagree; the pixel's flow is set to
// NaN, which FitActivations leaves out. Pixels whose target leaves the
// image are dropped too. `forward` is from → to, `backward` to → from,
// both CV_32FC2 of the same size. Defaults are Sundaram et al.'s.
struct ConsistencyOptions {
  float alpha = 0.01f;
  float beta = 0.5f;  // px²
};
cv::Mat ConsistentFlow(const cv::Mat& forward, const cv::Mat& backward,
                       const ConsistencyOptions& options = {});

struct FitOptions {
  BoundedLsqOptions lsq;
  int min_points = 8;  // fewer sample points in the window: refuse
};

// The dense image displacement the basis predicts for activations `a` of
// the controls `outputs` (Σ_j a_j B_j, (*)), CV_32FC2 of `size`: each basis
// point's displacement d is splatted bilinearly at its point p (or, with
// `backward`, −d at p + d, the inverse field to first order) and spread by
// normalised convolution (Gaussian, `sigma_px`); pixels no point reaches
// get zero. The starting field for model-guided flow (DenseFlowFrom).
cv::Mat PredictedFlow(const MuscleBasis& basis, const std::vector<int>& outputs,
                      const Eigen::VectorXf& a, cv::Size size, bool backward,
                      float sigma_px = 3.0f);

// Solves (*) for the controls `outputs` using the basis points inside
// `window` (canonical pixels) and the flow there (bilinear samples; points
// where it is not finite are left out).
// Returns the activations in the order of `outputs`.
StatusOr<Eigen::VectorXf> FitActivations(const MuscleBasis& basis, const cv::Mat& flow,
                                         const cv::Rect2f& window, const std::vector<int>& outputs,
                                         const FitOptions& options = {});

}  // namespace mimic
