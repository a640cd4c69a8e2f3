// How each Material of face_mesh.h looks: albedo and Blinn-Phong specular
// terms, plus the background colour, and the per-vertex surface attributes
// the GL pass uploads once per topology (they do not change while the face
// moves).
//
// Colours are given in sRGB (what a person picks) and converted to linear
// light for shading; the fragment shader re-encodes to sRGB.
//
// The lash line: eyelid vertices on the lid's free margin (a mesh boundary
// edge, or touching an eye material) and the first rows of lid vertices
// behind it are darkened toward kLashColour, a band of ~2 mm on the upper
// lid and ~1 mm on the lower. It is what makes the eye read as an eye to a
// landmark detector (dlib's, docs/observer.md): open, the dark upper margin
// bounds the fissure; shut, the upper band lies on the lower lid's line and
// the two make the one dark line of a closed human eye. With the margin
// alone (one row) dlib took the crease shadow above a shut lid for the eye
// and read it open.
//
// The oral fissure: head-grid vertices on the mouth's slit (a boundary
// edge within kFissureReachMm of the lips' painted outline) and the row
// behind them are darkened toward kFissureColour, after the painted lip
// look, so closed lips meet in the one dark line a closed human mouth
// shows, and parted lips keep a dark inner margin. Without it the contact
// of closed lips was a faint shade and dlib put the inner-lip points on the
// lips' highlight bands: a closed mouth read openings from 0.02 to 0.21
// with only the face's scale changed (a real face: within 0.02).
//
// Paint fields (FaceMesh::paint): where a mesh carries them, brow, lip and
// hair vertices get the skin's look as their base and the fragment shader
// blends the brow, lip and hair looks in by a smoothstep of the
// interpolated signed distance (kBrowFeatherMm etc. either side of the
// outline), and the eye-socket backing gets kSocketColour. Meshes without
// paint fields are shaded by their per-vertex materials.
//
// Thread-safety: immutable tables and pure functions.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "common/face/face_mesh.h"
#include "common/render/image.h"

namespace mimic {

struct MaterialLook {
  Rgb albedo;              // sRGB
  float specular = 0.0f;   // Blinn-Phong specular strength, 0..1
  float shininess = 8.0f;  // Blinn-Phong exponent
};

// Indexed by static_cast<int>(Material).
const std::array<MaterialLook, static_cast<int>(Material::kCount)>& MaterialLooks();
inline const MaterialLook& LookOf(Material m) { return MaterialLooks()[static_cast<int>(m)]; }

inline constexpr Rgb kBackground{118, 124, 132};  // neutral cool grey
inline constexpr Rgb kLashColour{28, 18, 14};
// Blend toward kLashColour by rows of lid vertices away from the margin
// (row 0 = the margin; rows are ~0.9 mm apart near the fissure).
inline constexpr std::array<float, 3> kUpperLashProfile{1.0f, 1.0f, 0.25f};
inline constexpr std::array<float, 2> kLowerLashProfile{0.7f, 0.2f};
inline constexpr Rgb kFissureColour{66, 26, 28};
// Blend toward kFissureColour by rows of lip vertices away from the slit.
inline constexpr std::array<float, 3> kFissureProfile{1.0f, 0.6f, 0.2f};
inline constexpr float kFissureReachMm = 0.5f;
// Shadowed caruncle pink, seen through the canthi.
inline constexpr Rgb kSocketColour{150, 100, 94};
// Half-widths (mm) of the soft edge of the painted outlines.
inline constexpr float kBrowFeatherMm = 0.9f;
inline constexpr float kLipFeatherMm = 0.45f;
inline constexpr float kHairFeatherMm = 1.5f;

// sRGB 8-bit to linear [0, 1] (IEC 61966-2-1 transfer function).
Eigen::Vector3f SrgbToLinear(Rgb c);

// Per-vertex shading inputs, laid out for one interleaved vertex buffer.
struct SurfaceAttributes {
  float albedo[3];  // linear
  float specular;
  float shininess;
  float paint[4];  // FaceMesh::paint, or "outside everything" without it
  float fissure;   // blend toward kFissureColour over the painted looks
};
static_assert(sizeof(SurfaceAttributes) == 10 * sizeof(float));

// 1 for eyelid vertices on the lash line, else 0 (see header comment).
std::vector<float> LashLineWeights(const FaceMesh& mesh);

// The oral fissure's blend toward kFissureColour per vertex:
// kFissureProfile by rows away from the mouth's slit, 0 elsewhere and on
// meshes without paint fields (see header comment).
std::vector<float> FissureBandWeights(const FaceMesh& mesh);

// The lash band's blend toward kLashColour per vertex: kUpperLashProfile or
// kLowerLashProfile by rows of lid vertices away from the margin, 0 off it.
std::vector<float> LashBandWeights(const FaceMesh& mesh);

// Albedo and specular per vertex from the materials and the lash line.
std::vector<SurfaceAttributes> MakeSurfaceAttributes(const FaceMesh& mesh);

}  // namespace mimic
