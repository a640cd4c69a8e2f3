// FaceTexture: a picture of a person's face and where each mesh vertex
// samples it, for the GL face pass's personalised face (gl_face_pass.h).
// A plain value: the renderer consumes it as data; what fills it
// (common/appearance) knows nothing about GL.
//
// Per vertex: `uvw` = (u, v, w), u and v in [0, 1] across the image (v down
// from the top row), w in [0, 1] how much of the vertex's albedo is the
// picture's (0: the generic look); `rest_normal` is the vertex's normal on
// the undeformed face, head frame: the picture already carries the
// shading of that shape, so the pass lights a textured point only by how
// its shading changed since (no double shading). `offset` (mm, head frame)
// moves each vertex onto the person: the part of their face's shape the
// generated head's parameters do not reach; the pass adds it to every
// mesh it draws with this texture. `skin` is the sRGB colour
// the generic skin takes where the picture fades out, so the seam does not
// show.
//
// Thread-safety: a value.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "common/render/image.h"

namespace mimic {

struct FaceTexture {
  RgbImage image;
  std::vector<Eigen::Vector3f> uvw;
  std::vector<Eigen::Vector3f> rest_normal;
  std::vector<Eigen::Vector3f> offset;
  Rgb skin{0, 0, 0};

  bool empty() const { return image.bytes.empty(); }
};

}  // namespace mimic
