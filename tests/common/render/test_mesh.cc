#include "tests/common/render/test_mesh.h"

#include <cmath>
#include <functional>

namespace mimic::testing {
namespace {

constexpr float kPi = 3.14159265358979f;

// Appends an ellipsoid tessellated by latitude/longitude around +z (so the
// pole faces the viewer and material bands are rings around it), with
// `material(unit direction)` per vertex. Triangles wind counter-clockwise
// seen from outside.
void AddEllipsoid(const Eigen::Vector3f& centre, const Eigen::Vector3f& radii, int rings,
                  int segments, const std::function<Material(const Eigen::Vector3f&)>& material,
                  FaceMesh* mesh) {
  const uint32_t base = static_cast<uint32_t>(mesh->positions.size());
  for (int i = 0; i <= rings; ++i) {
    const float theta = kPi * static_cast<float>(i) / static_cast<float>(rings);  // from +z
    for (int j = 0; j <= segments; ++j) {
      const float phi = 2 * kPi * static_cast<float>(j) / static_cast<float>(segments);
      const Eigen::Vector3f d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                              std::cos(theta));
      mesh->positions.push_back(centre + radii.cwiseProduct(d));
      mesh->normals.push_back(d.cwiseQuotient(radii).normalized());
      mesh->materials.push_back(material(d));
    }
  }
  const uint32_t row = static_cast<uint32_t>(segments + 1);
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      const uint32_t a = base + static_cast<uint32_t>(i) * row + static_cast<uint32_t>(j);
      const uint32_t b = a + row, c = a + 1, d = b + 1;
      mesh->triangles.push_back({a, b, c});
      mesh->triangles.push_back({c, b, d});
    }
  }
}

}  // namespace

TestHead MakeTestHead(bool with_eyes) {
  TestHead h;
  const Eigen::Vector3f skull_centre(0, -20, -40), skull_radii(75, 105, 85);
  AddEllipsoid(skull_centre, skull_radii, 48, 64, [](const Eigen::Vector3f&) { return Material::kSkin; },
               &h.mesh);
  auto skin_z = [&](float x, float y) {
    const float u = (x - skull_centre.x()) / skull_radii.x();
    const float v = (y - skull_centre.y()) / skull_radii.y();
    return skull_centre.z() + skull_radii.z() * std::sqrt(1 - u * u - v * v);
  };
  h.cheek = {45, -45, skin_z(45, -45)};
  h.forehead = {0, 45, skin_z(0, 45)};

  if (with_eyes) {
    const float eye_r = 12;
    auto eye_material = [](const Eigen::Vector3f& d) {
      if (d.z() > std::cos(0.20f)) return Material::kPupil;
      if (d.z() > std::cos(0.50f)) return Material::kIris;
      return Material::kSclera;
    };
    for (float side : {1.0f, -1.0f}) {
      const Eigen::Vector3f c(side * 32, 0, skin_z(32, 0) + 2);
      AddEllipsoid(c, Eigen::Vector3f::Constant(eye_r), 24, 32, eye_material, &h.mesh);
      (side > 0 ? h.left_pupil : h.right_pupil) = c + Eigen::Vector3f(0, 0, eye_r);
      if (side > 0) {
        const Eigen::Vector3f d = Eigen::Vector3f(std::sin(0.9f), 0, std::cos(0.9f));
        h.left_sclera = c + eye_r * d;
      }
    }
  }

  // Lips: a flattened ellipsoid; the band around its front pole is the dark
  // mouth slot.
  const Eigen::Vector3f lip_centre(0, -75, skin_z(0, -75) - 4), lip_radii(28, 10, 10);
  h.lips_begin = h.mesh.positions.size();
  AddEllipsoid(lip_centre, lip_radii, 24, 48,
               [](const Eigen::Vector3f& d) {
                 return std::abs(d.y()) < 0.25f && d.z() > 0.3f ? Material::kMouthInterior
                                                                 : Material::kLip;
               },
               &h.mesh);
  h.lips_end = h.mesh.positions.size();
  h.mouth_centre = lip_centre + Eigen::Vector3f(0, 0, lip_radii.z());
  const Eigen::Vector3f up(0, std::sin(0.6f), std::cos(0.6f));
  h.upper_lip = lip_centre + lip_radii.cwiseProduct(up);
  return h;
}

}  // namespace mimic::testing
