// BlendshapeMap: the fitted table from Mimic's motor vector to a set of
// named blendshapes (ARKit's 52 or the VRM presets) that avatar software
// animates, and how well the fit explains the face.
//
// The fit (FitBlendshapeMap): drive the face model with each face control c
// alone at full activation and take its settled displacement field D_c
// (FaceModel::MuscleDisplacementField); with the shapes' fields B_k
// (blendshape_basis.h) find the weights that best explain that geometry,
//
//   w_c = argmin_{w in [0,1]^K} 1/2 sum_v | D_c(v) - sum_k w_k B_k(v) |^2
//                               + sum_k lambda_k w_k,
//   lambda_k = 0.1 |D_c| |B_k|,
//
// a box-constrained least-squares problem over every vertex with an L1
// price that keeps a control's explanation to the few shapes that carry it,
// solved by cyclic coordinate descent on the K x K normal equations; the
// shapes it keeps are then refitted without the price (which shrinks them). Per frame the
// weights are linear in the activations, as the muscles' displacements are
// (jaw and lids are rotations; their full-activation fields linearise them):
//
//   s_k(y) = clamp( sum_c W_kc y_c, 0, 1 ).
//
// Head pose does not enter s; it goes out as the head bone (vmc_encoder.h).
//
// The reverse question — can Mimic make shape k at all — is the same fit
// the other way, min_{y in [0,1]^24} |B_k - sum_c y_c D_c|^2, whose
// explained fraction 1 - |residual|^2 / |B_k|^2 is `reach`.
//
// Units: millimetres of vertex displacement; weights and activations in
// [0, 1]. Thread-safety: immutable after the fit; Evaluate from any thread.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/face/face_model.h"
#include "common/motor/motor_set.h"
#include "receiver/avatar/blendshape_basis.h"

namespace mimic {

enum class BlendshapeNames { kArkit, kVrm };

// How well the shapes explain one control's geometry.
struct ControlResidual {
  float field_max_mm = 0;  // the control's own largest displacement
  float mean_mm = 0;       // mean vertex error over the vertices that move (> 0.1 mm)
  float max_mm = 0;        // largest vertex error
  float explained = 0;     // 1 - |residual|^2 / |D_c|^2
};

// How well the controls make one shape.
struct ShapeReach {
  float shape_max_mm = 0;  // the shape's largest displacement (0: no geometry)
  float explained = 0;     // 1 - |B_k - D y|^2 / |B_k|^2 at the best y
};

class BlendshapeMap {
 public:
  int size() const { return static_cast<int>(names_.size()); }
  const std::vector<std::string>& names() const { return names_; }
  // K x kNumMuscles.
  const Eigen::MatrixXf& weights() const { return weights_; }
  const std::vector<ControlResidual>& residuals() const { return residuals_; }
  const std::vector<ShapeReach>& reach() const { return reach_; }

  // s(y) above; `out` gets size() values in [0, 1]. Non-finite inputs
  // count as rest.
  void Evaluate(const MotorVector& y, std::vector<float>* out) const;

 private:
  friend BlendshapeMap FitBlendshapeMap(const FaceModel&, const std::vector<DisplacementField>&,
                                        const std::vector<std::string_view>&);
  std::vector<std::string> names_;
  Eigen::MatrixXf weights_;
  std::vector<ControlResidual> residuals_;
  std::vector<ShapeReach> reach_;
};

// The fit above for any basis (one field per name).
BlendshapeMap FitBlendshapeMap(const FaceModel& model, const std::vector<DisplacementField>& basis,
                               const std::vector<std::string_view>& names);
// ARKit's 52 or the VRM presets on `model`'s own mesh (~0.1 s).
BlendshapeMap FitBlendshapeMap(const FaceModel& model, BlendshapeNames names);

// Minimises 0.5 w'Gw - b'w + penalty'w over w in [0, 1]^n (G symmetric
// positive semi-definite); coordinates with G_kk = 0 stay 0.
Eigen::VectorXd BoxLeastSquares(const Eigen::MatrixXd& gram, const Eigen::VectorXd& b,
                                const Eigen::VectorXd& penalty);

}  // namespace mimic
