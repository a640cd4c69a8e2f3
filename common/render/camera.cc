#include "common/render/camera.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

namespace mimic {
namespace {

constexpr float kDegToRad = 3.14159265358979f / 180.0f;

Eigen::Matrix4f Translation(const Eigen::Vector3f& t) {
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<3, 1>(0, 3) = t;
  return m;
}

Eigen::Matrix4f Linear(const Eigen::Matrix3f& a) {
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<3, 3>(0, 0) = a;
  return m;
}

// OpenGL's perspective projection (right-handed eye space, depth to [-1, 1]).
Eigen::Matrix4f Perspective(float fov_y_rad, float aspect, float near_mm, float far_mm) {
  const float f = 1.0f / std::tan(fov_y_rad / 2);
  Eigen::Matrix4f m = Eigen::Matrix4f::Zero();
  m(0, 0) = f / aspect;
  m(1, 1) = f;
  m(2, 2) = (far_mm + near_mm) / (near_mm - far_mm);
  m(2, 3) = 2 * far_mm * near_mm / (near_mm - far_mm);
  m(3, 2) = -1;
  return m;
}

}  // namespace

ViewTransform MakeViewTransform(const CameraOptions& camera, const MotorVector& motor, int width,
                                int height) {
  const MotorVector y = ClampToRange(motor);
  ViewTransform out;
  out.width = width;
  out.height = height;
  const float aspect = static_cast<float>(width) / static_cast<float>(std::max(height, 1));
  const float fov = camera.fov_y_deg * kDegToRad;
  const float view_h = 2 * camera.distance_mm * std::tan(fov / 2);
  const float view_w = view_h * aspect;

  const Eigen::Matrix3f rotation =
      (Eigen::AngleAxisf(-y[kHeadRoll], Eigen::Vector3f::UnitZ()) *
       Eigen::AngleAxisf(y[kHeadYaw], Eigen::Vector3f::UnitY()) *
       Eigen::AngleAxisf(y[kHeadPitch], Eigen::Vector3f::UnitX()))
          .toRotationMatrix();
  const Eigen::Vector3f& cf = camera.face_centre_mm;
  const Eigen::Vector3f& cr = camera.rotation_centre_mm;
  const Eigen::Vector3f offset(y[kHeadTx] * view_w, -y[kHeadTy] * view_h, 0.0f);
  out.model = Translation(offset) * Translation(cf) *
              Linear(Eigen::Matrix3f::Identity() * y[kHeadScale]) * Translation(-cf) *
              Translation(cr) * Linear(rotation) * Translation(-cr);

  // Camera on +z of the face centre looking down -z: the view matrix is a
  // pure translation.
  out.view = Translation(-(cf + Eigen::Vector3f(0, 0, camera.distance_mm)));
  // Depth range wide enough for a head at twice its size (scale 2).
  const float near_mm = std::max(10.0f, camera.distance_mm - 400.0f);
  const float far_mm = camera.distance_mm + 600.0f;
  out.projection = Perspective(fov, aspect, near_mm, far_mm);
  return out;
}

Eigen::Vector2f ProjectToPixel(const ViewTransform& view, const Eigen::Vector3f& p_mm) {
  const Eigen::Vector4f clip = view.projection * view.view * view.model * p_mm.homogeneous();
  if (clip.w() <= 0) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    return {nan, nan};
  }
  const float ndc_x = clip.x() / clip.w(), ndc_y = clip.y() / clip.w();
  return {(ndc_x + 1) * 0.5f * static_cast<float>(view.width),
          (1 - ndc_y) * 0.5f * static_cast<float>(view.height)};
}

}  // namespace mimic
