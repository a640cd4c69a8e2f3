// The teeth and the mouth bag behind the lips (face_builder.h).
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "common/face/face_builder.h"

namespace mimic::face_build {

void Builder::BuildTeeth() {
  // Each arch: a ribbon around a parabolic dental arch plus the biting
  // edge, with shallow grooves between the teeth.
  const int n = 41;  // odd: includes the midline
  const double hw = 22.5 * std::min(1.0, 0.5 + 0.5 * c.mouth_width) + 0.0;
  for (int arch = 0; arch < 2; ++arch) {
    const bool upper = arch == 0;
    const double z0 = upper ? 11.5 : 8.0;
    const double y_gum = upper ? L.mouth_y + 9.0 : L.mouth_y - 10.0;
    const double y_edge = upper ? L.mouth_y - 1.8 : L.mouth_y - 0.8;
    const double depth = 6.0;
    const Attachment a = upper ? Attachment::kBone : Attachment::kJaw;
    const float wj = upper ? 0.f : 1.f;
    // Tooth boundaries along |x| (incisors, laterals, canines, premolars).
    const double bounds[] = {0.0, 8.5, 15.0, 21.0};
    auto arch_point = [&](double s, double y, double inset) {
      const double x = s * hw;
      const double z = z0 - 17.0 * (x / hw) * (x / hw);
      Eigen::Vector2d t(1.0, -2.0 * 17.0 * x / (hw * hw));
      t.normalize();
      const Eigen::Vector2d nrm(t.y(), -t.x());  // in x-z, toward the tongue
      return Eigen::Vector3d(x + nrm.x() * inset, y, z + nrm.y() * inset);
    };
    // Layers: gum (front), tooth face, biting edge (front, back), gum (back).
    const int layers = 5;
    const size_t base = g.mesh.positions.size();
    for (int j = 0; j < n; ++j) {
      const double s = -1.0 + 2.0 * j / (n - 1);
      const double ax = std::abs(s * hw);
      double groove = 0.0;
      for (double b : bounds) groove += 0.7 * Gauss(ax - b, 0.6);
      for (int l = 0; l < layers; ++l) {
        double y = y_gum, inset = 0.0;
        Material m = Material::kTeeth;
        if (l == 0) {
          m = Material::kLip;
        } else if (l == 1) {
          y = y_gum + (upper ? -2.5 : 2.5);
          inset = groove;
        } else if (l == 2) {
          y = y_edge + (upper ? 1.0 : -1.0) * 0.6 * groove;  // rounded tooth tips
          inset = groove;
        } else if (l == 3) {
          y = y_edge;
          inset = depth * 0.6;
        } else {
          inset = depth;
        }
        const Eigen::Vector3d p = arch_point(s, y, inset);
        AddVertex(p, m, Label(FaceArea::kTeeth, p.x()), a, wj);
      }
    }
    for (int j = 0; j < n; ++j) {
      for (int l = 0; l < layers; ++l) {
        g.mirror[base + j * layers + l] = static_cast<uint32_t>(base + (n - 1 - j) * layers + l);
      }
    }
    for (int j = 0; j + 1 < n; ++j) {
      for (int l = 0; l + 1 < layers; ++l) {
        const uint32_t v00 = static_cast<uint32_t>(base + j * layers + l);
        const uint32_t v01 = v00 + 1;
        const uint32_t v10 = static_cast<uint32_t>(base + (j + 1) * layers + l);
        const uint32_t v11 = v10 + 1;
        // Outward: front layers face away from the arch, the edge faces
        // down (upper) or up (lower), the back faces the tongue.
        const Eigen::Vector3f p = g.mesh.positions[v00];
        Eigen::Vector3f want;
        const Eigen::Vector3f away(p.x(), 0.f, p.z() + 20.f);
        if (l <= 1)
          want = away;
        else if (l == 2)
          want = Eigen::Vector3f(0, upper ? -1.f : 1.f, 0);
        else
          want = -away;
        AddOriented(v00, v10, v11, want);
        AddOriented(v00, v11, v01, want);
      }
    }
  }
}

void Builder::BuildMouthBag() {
  // A cup behind the lips opening toward +z; its lower part follows the
  // jaw with weights that grade from the roof (0) to the floor (1).
  const int nu = 21, nv = 14;
  const Eigen::Vector3d c(0, L.mouth_y - 4.0, 4.0);
  const double rx = L.mouth_half_width + 2.0, ry = 17.0, rz = 26.0;
  const size_t base = g.mesh.positions.size();
  for (int i = 0; i < nu; ++i) {
    const double a = (-1.0 + 2.0 * i / (nu - 1)) * 0.5 * kPi * 0.96;
    for (int j = 0; j < nv; ++j) {
      const double v = static_cast<double>(j) / (nv - 1);
      const double b = (v - 0.5) * kPi * 0.92;
      Eigen::Vector3d p = c + Eigen::Vector3d(rx * std::sin(a) * std::cos(b), -ry * std::sin(b),
                                              -rz * std::cos(a) * std::cos(b));
      // Tongue: the floor bulges up in the middle.
      if (v > 0.55) p.y() += 7.0 * Smooth(0.55, 0.85, v) * std::cos(a) * std::cos(a);
      const float wj = static_cast<float>(Smooth(0.35, 0.75, v));
      AddVertex(p, Material::kMouthInterior, Label(FaceArea::kMouthInterior, p.x()),
                wj > 0.5f ? Attachment::kJaw : Attachment::kBone, wj);
    }
  }
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      g.mirror[base + i * nv + j] = static_cast<uint32_t>(base + (nu - 1 - i) * nv + j);
    }
  }
  const Eigen::Vector3f cf = c.cast<float>() + Eigen::Vector3f(0, 0, 10.f);
  for (int i = 0; i + 1 < nu; ++i) {
    for (int j = 0; j + 1 < nv; ++j) {
      const uint32_t v00 = static_cast<uint32_t>(base + i * nv + j), v01 = v00 + 1;
      const uint32_t v10 = static_cast<uint32_t>(base + (i + 1) * nv + j), v11 = v10 + 1;
      const Eigen::Vector3f want = cf - g.mesh.positions[v00];
      AddOriented(v00, v10, v11, want);
      AddOriented(v00, v11, v01, want);
    }
  }
}

}  // namespace mimic::face_build
