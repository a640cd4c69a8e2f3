// Blendshape bases on Mimic's own head: the 52 ARKit face blendshapes and
// the VRM 0.x expression presets, each built as a displacement field on the
// rest mesh of FaceGeometry, so that Mimic's motor controls can be fitted
// against them (blendshape_fit.h).
//
// No ARKit reference head is available here, and a blendshape only has a
// geometry on some mesh: Apple specifies each shape in words ("upward
// movement of the left corner of the mouth"). Each shape is therefore built
// on Mimic's mesh from that description, with an amplitude of a full
// expression (docs/avatars.md lists them):
//   - rotations where the anatomy is a rotation: jawOpen is the mandible's
//     rotation about the condyle axis at the face's full opening, eyeBlink*
//     the lids' rotation about the eye to closure (with the upper orbit's
//     sulcus fill, FaceGeometry::sulcus_fill), eyeLook* the eyeballs';
//   - translations of the jaw for jawForward, jawLeft, jawRight;
//   - everything else as Gaussian pulls of anatomical handles (mouth
//     corners, lips, brows, cheeks, nose) restricted to the areas that
//     carry them:  d(v) = sum_h [area(v) in A_h] exp(-|p_v - c_h|^2 / r_h^2) m_h.
// Right shapes are exact mirrors of the left ones (FaceGeometry::mirror).
// tongueOut has no geometry (the mesh has no tongue) and is all zero.
// VRM presets are fixed combinations of the ARKit fields (table in the .cc).
//
// Left and right are the subject's own, in Mimic and in ARKit alike
// (ARKit's eyeLookInLeft is "a rightward gaze" of the left eye).
//
// Units: millimetres, head frame (face_mesh.h). Thread-safety: functions
// of their arguments.
#pragma once

#include <array>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "common/face/face_geometry.h"

namespace mimic {

using DisplacementField = std::vector<Eigen::Vector3f>;  // one per vertex, mm

inline constexpr int kNumArkitShapes = 52;
inline constexpr int kNumVrmPresets = 11;

// ARKit's names, in Apple's documentation order.
const std::array<std::string_view, kNumArkitShapes>& ArkitShapeNames();
// A, I, U, E, O, Blink_L, Blink_R, Joy, Angry, Sorrow, Fun.
const std::array<std::string_view, kNumVrmPresets>& VrmPresetNames();

// One field per ARKit shape, in ArkitShapeNames() order.
std::vector<DisplacementField> BuildArkitBasis(const FaceGeometry& geometry);
// One field per VRM preset, from the ARKit fields.
std::vector<DisplacementField> BuildVrmBasis(const std::vector<DisplacementField>& arkit);

}  // namespace mimic
