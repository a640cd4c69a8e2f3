// FaceGeometry: the generated rest shape of the head (Parke-style
// parametric face) plus everything the physics needs to know about each
// vertex: what it is made of, which anatomical area and side it belongs
// to, how it is attached (bone, jaw, eyelid or free skin), and the
// landmarks the muscles are placed from.
//
// Construction (all in millimetres, head frame of face_mesh.h):
//   - The skull, face and neck are one lofted surface: horizontal
//     cross-sections are superellipses of half-width W(y) and front/back
//     depths that follow profile curves (y from the neck at -200 mm to the
//     crown at +110 mm, closed by a dome and a neck cap). Columns are fixed
//     azimuths, so the grid is mirror-symmetric (x -> -x maps column k to
//     column N-k).
//   - Facial features are added to the front as a height field H(x, y)
//     (brow ridge, nose, cheeks, lips, chin) and the eye sockets are blended
//     onto the eyelid shell, an ellipsoid 1.5 mm outside the eyeball.
//   - The mouth and the two palpebral fissures are slits in the grid: along
//     one grid row the vertices between the corners are duplicated, the
//     upper copies belong to the upper lip (lid), the lower copies to the
//     lower one. The lips meet at rest; the lids are open by the fissure.
//   - Eyeballs (sclera, iris, pupil rings duplicated so material edges are
//     sharp), an eye-socket backing, upper and lower tooth arches and a
//     mouth-interior bag are separate parts.
//   Parke's conformation parameters move the landmarks (eye centres, mouth
//   corners, nose, jaw) and warp the grid columns so that slit corners stay
//   on the same grid columns: the topology (vertex count, triangles) does
//   not depend on the conformation.
//
// Thread-safety: a value; build once, then read from any thread.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "common/face/face_mesh.h"
#include "common/face/face_model.h"
#include "common/motor/motor_set.h"

namespace mimic {

// Anatomical area of a vertex (finer than the motor Region).
enum class FaceArea : uint8_t {
  kScalp = 0,
  kForehead,
  kBrow,
  kUpperLid,
  kLowerLid,
  kEyeSocket,  // skin of the orbit around the lids
  kEyeball,
  kNose,
  kCheek,
  kUpperLip,
  kLowerLip,
  kChin,
  kJaw,
  kMouthInterior,
  kTeeth,
  kEar,
  kNeck,
  kCount
};

const char* FaceAreaName(FaceArea area);

// The motor Region whose controls are expected to move an area: kBrows,
// kEyes, kMouth, or kHead for everything no facial control should move
// much (scalp, nose bridge, ears, neck). Lower nose and nasolabial skin
// count as mouth: the upper-lip elevators act there.
Region RegionOfArea(FaceArea area);

struct VertexLabel {
  FaceArea area = FaceArea::kScalp;
  Region region = Region::kHead;
  Side side = Side::kMidline;
};

// How a vertex's displacement is determined.
enum class Attachment : uint8_t {
  kSkin = 0,  // free skin node of the mass-spring tissue
  kBone,      // fixed to the skull (rigid, never moves)
  kJaw,       // rigidly carried by the mandible (weight 1)
  kUpperLid,  // kinematic: rotated about the eye centre (upper lid)
  kLowerLid,  // kinematic: rotated about the eye centre (lower lid)
};

struct Ellipsoid {
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();
  Eigen::Vector3f radii = Eigen::Vector3f::Ones();
  // <1 inside, 1 on the surface, >1 outside.
  float Level(const Eigen::Vector3f& p) const {
    return ((p - centre).array() / radii.array()).square().sum();
  }
};

// Landmarks after conformation; the muscles are placed from these.
struct FaceLandmarks {
  float eye_x = 31.5f;          // eyeball centres at (+-eye_x, 0, 0)
  float fissure_inner_x = 0.f;  // fissure corners, |x|
  float fissure_outer_x = 0.f;
  float mouth_y = -64.f;  // stomion height
  float mouth_half_width = 25.f;
  float mouth_corner_z = 0.f;
  float nasion_y = 8.f;
  float nose_tip_y = -36.f;
  float subnasale_y = -46.f;
  float chin_y = -102.f;
  float face_width = 1.f;     // lateral scale of the head
  float jaw_size = 1.f;       // vertical scale below the mouth
  float jaw_width = 1.f;      // lateral scale of the lower face
  float nose_width = 1.f;     // lateral scale of the alae
  float face_height = 1.f;    // vertical scale of the mid-face, from kMidFaceTopY down
  float eye_size = 1.f;       // scale of each eye (fissure, eyeball, lid shell, socket)
  float lip_thickness = 1.f;  // vertical scale of the vermilion
  float brow_dy = 0.f;        // the brows' rise over the default head's (mm)
  Eigen::Vector3f jaw_pivot = Eigen::Vector3f(0.f, -18.f, -78.f);  // condyle axis (along x)
  float jaw_max_angle = 0.38f;                                     // rad at jaw_open = 1
  Eigen::Vector3f jaw_glide = Eigen::Vector3f(0.f, -2.f, 5.f);     // condyle glide at jaw_open = 1
  Ellipsoid eyeball[2];    // [0] = subject's left (+x), [1] = right
  Ellipsoid lid_shell[2];  // the lids live on this shell, outside the eyeball

  // The mid-face, from under the eye sockets down to the mouth, stretches by
  // face_height (the eyes and everything above them stay): where a height
  // y of the default head lies on this one (mm; y above the mouth).
  static constexpr float kMidFaceTopY = -14.f;
  float MidFaceY(float y) const {
    return y < kMidFaceTopY ? kMidFaceTopY + (y - kMidFaceTopY) * face_height : y;
  }
};

// One head-grid column over an eye's upper socket: its vertices from the
// eye line (the upper lid's margin inside the fissure) up to 30 mm above
// it, bottom first, and the share of the sulcus under the column that
// fills when the lid is shut (1 over the middle of the socket, falling to
// 0 at its ends).
struct UpperOrbitColumn {
  std::vector<uint32_t> vertices;
  float fill = 0.f;
};

struct FaceGeometry {
  FaceMesh mesh;                       // rest shape, normals filled
  std::vector<VertexLabel> labels;     // per vertex
  std::vector<Attachment> attachment;  // per vertex
  std::vector<uint32_t> mirror;        // vertex index of the x -> -x partner
  // Bone attachment under each skin node: fraction of the jaw rotation the
  // underlying bone follows (0 = maxilla/skull, 1 = mandible).
  std::vector<float> jaw_weight;
  // Kinematic lids: full-closure rotation angle (rad, about +x through the
  // eye centre) times the per-vertex falloff; 0 for other vertices.
  std::vector<float> lid_angle;
  // Which eye a lid vertex belongs to (0 = left, 1 = right); -1 otherwise.
  std::vector<int8_t> eye_of;
  // Over each eye, the head-grid columns that cross the upper socket
  // ([0] = left eye), for the sulcus fill (face_model.cc, "Eyelids").
  std::vector<UpperOrbitColumn> upper_orbit_columns[2];
  // The sulcus fill per vertex: how far (mm, along +z) it comes forward
  // with its eye's upper lid shut at blink 1, in proportion to the lid's
  // closure below that. FaceModel measures it on its shut face; empty in a
  // geometry from BuildFaceGeometry alone.
  std::vector<float> sulcus_fill;
  // Skin-lattice edges (pairs of vertex indices, skin or boundary nodes).
  std::vector<std::array<uint32_t, 2>> skin_edges;
  // Vertices whose positions coincide at rest and should share a normal
  // (duplicated material rings on the eyeballs).
  std::vector<std::array<uint32_t, 2>> normal_twins;
  // Mouth-corner vertex on each side ([0] left, [1] right).
  uint32_t mouth_corner[2] = {0, 0};
  // Midline vertices of the lips at the slit (upper copy, lower copy).
  uint32_t upper_lip_mid = 0;
  uint32_t lower_lip_mid = 0;
  FaceLandmarks landmarks;
};

// Builds the face for `conformation` (each parameter clamped to [0.8, 1.2]).
FaceGeometry BuildFaceGeometry(const Conformation& conformation);

// Area-weighted smooth vertex normals of `mesh` (overwrites mesh->normals);
// twins get the average of their normals.
void ComputeNormals(FaceMesh* mesh, const std::vector<std::array<uint32_t, 2>>& twins);

}  // namespace mimic
