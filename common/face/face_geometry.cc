#include "common/face/face_geometry.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <Eigen/Geometry>

#include "common/face/face_builder.h"

namespace mimic {

const char* FaceAreaName(FaceArea area) {
  switch (area) {
    case FaceArea::kScalp:
      return "scalp";
    case FaceArea::kForehead:
      return "forehead";
    case FaceArea::kBrow:
      return "brow";
    case FaceArea::kUpperLid:
      return "upper_lid";
    case FaceArea::kLowerLid:
      return "lower_lid";
    case FaceArea::kEyeSocket:
      return "eye_socket";
    case FaceArea::kEyeball:
      return "eyeball";
    case FaceArea::kNose:
      return "nose";
    case FaceArea::kCheek:
      return "cheek";
    case FaceArea::kUpperLip:
      return "upper_lip";
    case FaceArea::kLowerLip:
      return "lower_lip";
    case FaceArea::kChin:
      return "chin";
    case FaceArea::kJaw:
      return "jaw";
    case FaceArea::kMouthInterior:
      return "mouth_interior";
    case FaceArea::kTeeth:
      return "teeth";
    case FaceArea::kEar:
      return "ear";
    case FaceArea::kNeck:
      return "neck";
    case FaceArea::kCount:
      break;
  }
  return "?";
}

Region RegionOfArea(FaceArea area) {
  switch (area) {
    case FaceArea::kForehead:
    case FaceArea::kBrow:
      return Region::kBrows;
    case FaceArea::kUpperLid:
    case FaceArea::kLowerLid:
    case FaceArea::kEyeSocket:
    case FaceArea::kEyeball:
      return Region::kEyes;
    case FaceArea::kUpperLip:
    case FaceArea::kLowerLip:
    case FaceArea::kChin:
    case FaceArea::kJaw:
    case FaceArea::kMouthInterior:
    case FaceArea::kTeeth:
      return Region::kMouth;
    default:
      return Region::kHead;
  }
}

void ComputeNormals(FaceMesh* mesh, const std::vector<std::array<uint32_t, 2>>& twins) {
  auto& n = mesh->normals;
  n.assign(mesh->positions.size(), Eigen::Vector3f::Zero());
  const auto& p = mesh->positions;
  for (const auto& t : mesh->triangles) {
    const Eigen::Vector3f fn = (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);
    n[t[0]] += fn;
    n[t[1]] += fn;
    n[t[2]] += fn;
  }
  for (const auto& tw : twins) {
    const Eigen::Vector3f s = n[tw[0]] + n[tw[1]];
    n[tw[0]] = s;
    n[tw[1]] = s;
  }
  for (auto& v : n) {
    const float len = v.norm();
    v = len > 1e-12f ? Eigen::Vector3f(v / len) : Eigen::Vector3f(0, 0, 1);
  }
}

FaceGeometry BuildFaceGeometry(const Conformation& conformation) {
  face_build::Builder b;
  auto clamp = [](float v) { return std::clamp(std::isfinite(v) ? v : 1.f, 0.8f, 1.2f); };
  b.c.face_width = clamp(conformation.face_width);
  b.c.eye_spacing = clamp(conformation.eye_spacing);
  b.c.nose_length = clamp(conformation.nose_length);
  b.c.mouth_width = clamp(conformation.mouth_width);
  b.c.jaw_size = clamp(conformation.jaw_size);
  b.c.face_height = clamp(conformation.face_height);
  b.c.jaw_width = clamp(conformation.jaw_width);
  b.c.nose_width = clamp(conformation.nose_width);
  b.c.eye_size = clamp(conformation.eye_size);
  b.c.lip_thickness = clamp(conformation.lip_thickness);
  b.c.brow_height = clamp(conformation.brow_height);
  b.Landmarks();
  b.BuildHeadGrid();
  b.BuildEyes();
  b.BuildTeeth();
  b.BuildMouthBag();
  b.g.landmarks = b.L;
  ComputeNormals(&b.g.mesh, b.g.normal_twins);
  return std::move(b.g);
}

}  // namespace mimic
