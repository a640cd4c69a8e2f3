// The head as a glTF 2.0 binary (.glb) for the browser viewer and other
// tools: the rest mesh (positions, normals, a colour per vertex from its
// material, triangles) with one morph target per blendshape field, named
// in mesh.extras.targetNames (which three.js and Blender read as the
// targets' names).
//
// Units: metres (glTF's), from the mesh's millimetres; glTF's frame is
// Mimic's head frame (+y up, +z out of the face, right-handed).
//
// Thread-safety: a function of its arguments.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "common/face/face_mesh.h"
#include "receiver/avatar/blendshape_basis.h"

namespace mimic {

// The .glb bytes; `names` and `targets` pair up.
std::string HeadGlb(const FaceMesh& rest, const std::vector<DisplacementField>& targets,
                    const std::vector<std::string_view>& names);

}  // namespace mimic
