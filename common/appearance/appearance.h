// Appearance: the person's own face, captured once at calibration
// (sender/appearance) and drawn by the receiver instead of the generic
// head: the fitted shape of the generated head (Conformation), a picture
// of the face (a JPEG crop of the chosen neutral frame) and the projection
// that maps the model's rest vertices into that picture. It carries no
// per-vertex data: the receiver builds the conformed head and computes
// every vertex's texture coordinate itself (MakeFaceTexture), so the
// value stays a few kilobytes whatever the mesh.
//
// Projection of a rest vertex p (mm, head frame of face_mesh.h) to the
// texture (pixels, x right, y down, origin at the top-left corner):
//
//   u(p) = s · Π · R · p + t + W(s · Π · R · p + t)
//   R = Rz(−roll) · Ry(yaw) · Rx(pitch),  Π = [[1,0,0],[0,−1,0]]
//
// the landmark teacher's weak perspective (sender/calib/landmark_teacher.h)
// in the crop's pixels, and W a Gaussian radial-basis warp through the
// anchors a_k (where the fitted model's landmarks land) with W(a_k) = o_k
// (the person's landmark minus the model's): the residual the shape fit
// leaves. W = Σ_k c_k exp(−|x − a_k|² / 2σ²), the c_k solved from the
// anchors (a small ridge keeps it smooth); far from the anchors W fades to
// zero. The head follows the warp: MakeFaceTexture moves every vertex in
// front of the back of the skull by W unprojected, Rᵀ (W_x, −W_y, 0) / s
// mm, so the drawn head's landmarks are the person's, the picture lands
// on it as the camera saw it, and the person's eyes and lips stay on the
// head's own eyeballs, lids and slit; each eye moves as one part (its
// eyeball by W at the eye's centre, its socket by that one's height and
// depth), so the shut lids meet.
//
// Limits (checked by ValidateAppearance before anything is built from
// one; a value that fails is refused with one Status naming the rule and
// the generic face stays): JPEG ≤ kAppearanceMaxJpegBytes, texture sides in
// [16, 512], conformation in [0.8, 1.2], angles within ±1 rad, scale in
// (0, 50] px/mm, offsets and anchors within ±4096 px, warp offsets within
// 64 px, ≤ 68 anchors, ≤ 64 outline points within ±4096 px and a fade
// in [0.5, 256] px, every float finite; the serialised message ≤
// kAppearanceMaxBytes.
//
// Thread-safety: values and pure functions.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/base/status.h"
#include "common/face/face_mesh.h"
#include "common/face/face_model.h"
#include "common/render/face_texture.h"
#include "common/render/image.h"

namespace mimic {

namespace profile {
class Appearance;
}

inline constexpr size_t kAppearanceMaxJpegBytes = 24 * 1024;
inline constexpr size_t kAppearanceMaxBytes = 32 * 1024;
inline constexpr int kAppearanceMinTextureSide = 16;
inline constexpr int kAppearanceMaxTextureSide = 512;
inline constexpr int kAppearanceMaxAnchors = 68;
inline constexpr int kAppearanceMaxOutline = 64;

struct TextureProjection {
  float roll = 0, yaw = 0, pitch = 0;  // radians
  float scale_px_per_mm = 1;
  Eigen::Vector2f offset_px = Eigen::Vector2f::Zero();
  std::vector<Eigen::Vector2f> warp_anchor;  // texture px
  std::vector<Eigen::Vector2f> warp_offset;  // texture px, one per anchor
  float warp_sigma_px = 10;
  // The face's outline in the texture (closed polygon, texture px, at most
  // kAppearanceMaxOutline points; empty: no outline): what lies outside it
  // is not the face (background, the neck, the ears), so the texture fades
  // out over `outline_fade_px` inside it.
  std::vector<Eigen::Vector2f> outline;
  float outline_fade_px = 4;
};

enum class AppearanceSource : uint8_t { kCamera = 1, kPicture = 2 };

struct Appearance {
  Conformation conformation;
  TextureProjection projection;
  std::vector<uint8_t> jpeg;
  int texture_width = 0, texture_height = 0;
  int64_t source_frame = -1;
  AppearanceSource source = AppearanceSource::kCamera;
};

// The limits above (the JPEG is not decoded here: DecodeTexture does).
Status ValidateAppearance(const Appearance& a);

void ToProto(const Appearance& a, profile::Appearance* out);
// Validates too: kCorrupt naming the first rule broken.
StatusOr<Appearance> FromProto(const profile::Appearance& in);

// The value as bytes (the profile.Appearance message) and back; Parse
// refuses more than kAppearanceMaxBytes before parsing.
std::string SerializeAppearance(const Appearance& a);
StatusOr<Appearance> ParseAppearance(const std::string& bytes);

// The JPEG decoded to an sRGB picture; kCorrupt if it does not decode or
// decodes to another size than the one stated.
StatusOr<RgbImage> DecodeTexture(const Appearance& a);

// Where the rest vertex p lands in the texture, pixels (the formula above).
Eigen::Vector2f ProjectToTexture(const TextureProjection& projection, const Eigen::Vector3f& p);

// How well the camera saw the rest vertex p with rest normal n and
// material m, in [0, 1], before the picture's border is taken into account
// (the facing, oval and material terms of MakeFaceTexture).
float FaceSeenWeight(const Conformation& c, const TextureProjection& projection,
                     const Eigen::Vector3f& p, const Eigen::Vector3f& n, Material m);

// Everything the GL pass needs to draw the person on `rest` (the rest mesh
// of FaceModel(a.conformation)): the decoded texture, each vertex's (u, v,
// w), rest normal and offset, and the skin colour for the untextured head. w is
// 1 where the camera saw the face well: skin, lip, brow, lid and eye vertices
// facing the camera (the rotated rest normal's z ≥ 0.5, fading out by
// 0.25), inside the face's oval (head frame, about the hairline to under
// the chin, cheek to cheek), inside the outline and at least 4 px inside
// the picture, each edge feathered; teeth and the mouth's inside stay 0.
StatusOr<FaceTexture> MakeFaceTexture(const Appearance& a, const FaceMesh& rest);

}  // namespace mimic
