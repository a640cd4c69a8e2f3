// GL drawing: draws a FaceMesh with two-light Blinn-Phong shading into an
// offscreen, multisampled framebuffer object, resolves it, and reads it back
// or blits it to the window. Needs a current OpenGL 3.3 core context (made
// by glfw_context.h or anything else); knows nothing about windows.
//
// Buffers. Positions and normals change every frame: each lives in its own
// GL_DYNAMIC_DRAW buffer refilled with glBufferSubData straight from the
// mesh's vectors (Eigen::Vector3f is three packed floats). Triangles and the
// per-vertex surface attributes (materials.h) change only with the topology,
// which Upload detects by comparing against the last mesh it saw. The
// optional wrinkle values (FaceMesh::wrinkle) change every frame and are
// refilled like the positions (zeros when the mesh has none).
//
// Shading (view space, per fragment; Blinn 1977):
//   c = k_a·a + Σ_i L_i · ( a · max(0, (n·l_i + w)/(1 + w)) + k_s · (n·h_i)^s )
//   h_i = normalize(l_i + v)
// with albedo a, ambient k_a, light colours L_i and directions l_i (a warm
// key light high on the viewer's left, a cool fill from the right), a small
// wrap w that softens the terminator on skin, per-vertex specular k_s and
// exponent s. Lighting is in linear light; the result is encoded to sRGB.
// Wrinkles (FaceMesh::wrinkle; the sign of a depth d picks the kind): line
// wrinkles (forehead, crow's feet) are a height field H = -|d| D c^n in mm
// with c = (1 + cos(2 pi t / 9 mm)) / 2 along the line coordinate t
// (n = 4, D = 1 mm forehead; n = 8, D = 0.5 mm crow's feet), bump-shaded:
// the normal is tilted by H's surface gradient from screen derivatives
// (Mikkelsen 2010), and the albedo scaled by 1 - |d| k c^n. Creases
// (nasolabial fold, infraorbital furrow) scale the albedo by
// 1 - k |d| g, g = exp(-(s / w)^2) for signed distance s (fold: k = 0.7,
// w = 2.5 mm on the lip side, 7 mm on the cheek side; furrow: k = 0.6,
// w = 1.5 / 2.5 mm); the fold is also a height field, a 1 mm groove
// (-|d| g) beside a 1.2 mm heap of the cheek 5 mm out, bump-shaded as
// the lines are.
// The person's face (SetTexture, face_texture.h): where the per-vertex
// weight w > 0 the colour is mixed toward the texture T times the change
// of the lights' irradiance E since the rest shape,
//   c = mix(c, T(u, v) · clamp(E(n) / E(n_rest), 0.3, 2) · wrinkle, w),
// each vertex is moved by its offset, and the generic skin is tinted
// toward the person's (docs/renderer.md, docs/appearance.md).
// Back faces are culled except on the two-sided parts (mouth interior,
// socket backing, eyeballs; see DrawOrder in the .cc), which are lit on
// both faces (the normal flips on back faces) because the inside of the
// mouth is seen from within.
//
// Thread-safety: uses the current GL context; one thread.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "common/base/status.h"
#include "common/face/face_mesh.h"
#include "common/render/camera.h"
#include "common/render/face_texture.h"
#include "common/render/image.h"

namespace mimic {

class GlFacePass {
 public:
  // Compiles the shaders and makes the framebuffers: `samples` is the
  // multisample count asked for (clamped to what the driver offers; 1 = no
  // multisampling).
  static StatusOr<std::unique_ptr<GlFacePass>> Create(int width, int height, int samples);
  ~GlFacePass();  // the context that created it must be current
  GlFacePass(const GlFacePass&) = delete;
  GlFacePass& operator=(const GlFacePass&) = delete;

  // Sends the mesh to the GPU. InvalidArgument if its arrays disagree in
  // length or a triangle names a vertex that does not exist.
  Status Upload(const FaceMesh& mesh);

  // The person's face (face_texture.h) on every mesh of the same vertex
  // count from now on; an empty texture goes back to the generic face.
  // InvalidArgument for arrays that disagree in length.
  Status SetTexture(const FaceTexture& texture);
  // How much of the texture (its picture, skin tint and offsets) is drawn,
  // clamped to [0, 1]: the receiver's cross-fade from the generic face.
  void SetTextureWeight(float weight);

  // Clears to the background and draws the last uploaded mesh.
  Status Draw(const ViewTransform& view);

  // The drawn frame, top row first.
  StatusOr<RgbImage> ReadBack();

  // Copies the drawn frame into the default framebuffer (0) of the given
  // size, scaling if needed; the caller swaps buffers.
  void BlitToDefault(int framebuffer_width, int framebuffer_height);

  int width() const { return width_; }
  int height() const { return height_; }
  int samples() const { return samples_; }

 private:
  GlFacePass() = default;
  Status Init(int width, int height, int samples);
  void Resolve();

  int width_ = 0, height_ = 0, samples_ = 1;
  uint32_t program_ = 0;
  uint32_t vao_ = 0;
  uint32_t position_buffer_ = 0, normal_buffer_ = 0, surface_buffer_ = 0, index_buffer_ = 0;
  uint32_t wrinkle_buffer_ = 0;
  bool wrinkle_empty_ = true;  // the buffer holds zeros
  // The face texture (SetTexture).
  uint32_t texture_buffer_ = 0;  // (u, v, w), rest normal, offset per vertex, interleaved
  uint32_t texture_ = 0;
  size_t texture_vertices_ = 0;  // 0: no texture
  // Multisampled target (colour + depth) and its single-sample resolve.
  uint32_t draw_fbo_ = 0, draw_colour_ = 0, draw_depth_ = 0;
  uint32_t resolve_fbo_ = 0, resolve_colour_ = 0;
  int u_model_view_ = -1, u_projection_ = -1, u_normal_matrix_ = -1;
  int u_textured_ = -1, u_skin_tint_ = -1, u_appearance_ = -1;
  float texture_weight_ = 1;
  // The topology currently on the GPU.
  size_t vertex_count_ = 0;
  size_t one_sided_count_ = 0;  // leading triangles of the index buffer drawn culled
  std::vector<std::array<uint32_t, 3>> triangles_;
  std::vector<Material> materials_;
  std::vector<Eigen::Vector4f> paint_;
  std::vector<uint8_t> readback_;  // RGBA rows from glReadPixels, bottom first
};

}  // namespace mimic
