// How each Material of face_mesh.h looks: albedo and Blinn-Phong specular
// terms, plus the background colour, and the per-vertex surface attributes
// the GL pass uploads once per topology (they do not change while the face
// moves).
//
// Colours are given in sRGB (what a person picks) and converted to linear
// light for shading; the fragment shader re-encodes to sRGB.
//
// The lash line: eyelid vertices on the lid's free margin (a mesh boundary
// edge, or touching an eye material) are darkened toward kLashColour so the
// lid edge reads as lashes at a distance.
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
inline constexpr Rgb kLashColour{46, 30, 24};
inline constexpr float kLashBlend = 0.65f;

// sRGB 8-bit to linear [0, 1] (IEC 61966-2-1 transfer function).
Eigen::Vector3f SrgbToLinear(Rgb c);

// Per-vertex shading inputs, laid out for one interleaved vertex buffer.
struct SurfaceAttributes {
  float albedo[3];  // linear
  float specular;
  float shininess;
};
static_assert(sizeof(SurfaceAttributes) == 5 * sizeof(float));

// 1 for eyelid vertices on the lash line, else 0 (see header comment).
std::vector<float> LashLineWeights(const FaceMesh& mesh);

// Albedo and specular per vertex from the materials and the lash line.
std::vector<SurfaceAttributes> MakeSurfaceAttributes(const FaceMesh& mesh);

}  // namespace mimic
