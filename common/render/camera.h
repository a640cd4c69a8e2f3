// The renderer's camera and head placement: pure matrix math, no GL, so the
// tests (and the synthetic actor later) can project a known mesh point to
// the pixel where the renderer draws it.
//
// Frames and units. The mesh is in the head frame of face_mesh.h
// (millimetres; +x subject's left = viewer's right, +y up, +z toward the
// viewer). The camera sits on +z, `distance_mm` in front of the face centre,
// looking down -z with +y up; a pinhole with vertical field of view
// `fov_y_deg`. Pixels: origin at the image's top-left corner, +x right,
// +y down, pixel centres at half-integers.
//
// Head pose (motor_set.h kHeadTx..kHeadPitch) becomes the model matrix
//   M = T(offset) · T(c_f) · S(scale) · T(-c_f) · T(c_r) · R · T(-c_r)
//   R = Rz(-roll) · Ry(yaw) · Rx(pitch)
// where c_f is the face centre (the aim point), c_r the head's rotation
// centre (inside the skull, so yaw swings the face as a neck turn would),
// and offset = (tx · W, -ty · H, 0) with W, H the width and height of the
// view at the face centre's depth, so tx = 0.1 moves the face centre a
// tenth of the image width to the right. Roll > 0 turns the face clockwise
// in the image; yaw > 0 turns it toward the viewer's right (the subject's
// left); pitch > 0 tips the nose down.
//
// Thread-safety: values and pure functions.
#pragma once

#include <Eigen/Core>

#include "common/motor/motor_set.h"

namespace mimic {

struct CameraOptions {
  float distance_mm = 700.0f;   // camera to face centre
  float fov_y_deg = 24.0f;      // vertical field of view
  Eigen::Vector3f face_centre_mm{0.0f, -20.0f, 20.0f};
  Eigen::Vector3f rotation_centre_mm{0.0f, -20.0f, -60.0f};
};

// Everything a draw needs to place the head: column-vector convention,
// clip = projection · view · model · p.
struct ViewTransform {
  Eigen::Matrix4f model;
  Eigen::Matrix4f view;
  Eigen::Matrix4f projection;
  int width = 0;   // pixels
  int height = 0;  // pixels
};

// The transform for an image of width x height pixels and the head pose in
// `motor` (its muscle entries are ignored). Pose values are clamped to the
// motor set's ranges.
ViewTransform MakeViewTransform(const CameraOptions& camera, const MotorVector& motor, int width,
                                int height);

// Where head-frame point `p_mm` lands in the image, in pixels (top-left
// origin). Points behind the camera project to NaN.
Eigen::Vector2f ProjectToPixel(const ViewTransform& view, const Eigen::Vector3f& p_mm);

}  // namespace mimic
