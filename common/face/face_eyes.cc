// The eyeballs (face_builder.h).
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "common/face/face_builder.h"

namespace mimic::face_build {

void Builder::BuildEyes() {
  // Left eye built in its own frame, right eye = mirror image.
  const int seg = 32;
  const double r_pupil = 2.3, r_iris = 6.0;
  const double R = L.eyeball[0].radii.x();
  // Polar angles of the rings; material boundaries are duplicated rings.
  struct Ring {
    double phi;
    Material m;
  };
  std::vector<Ring> rings;
  const double phi_p = std::asin(r_pupil / R), phi_i = std::asin(r_iris / R);
  rings.push_back({phi_p * 0.5, Material::kPupil});
  rings.push_back({phi_p, Material::kPupil});
  rings.push_back({phi_p, Material::kIris});
  rings.push_back({0.5 * (phi_p + phi_i), Material::kIris});
  rings.push_back({phi_i, Material::kIris});
  rings.push_back({phi_i, Material::kSclera});
  for (int i = 1; i <= 9; ++i)
    rings.push_back({phi_i + (2.7 - phi_i) * i / 9.0, Material::kSclera});
  const size_t first = g.mesh.positions.size();
  for (int e = 0; e < 2; ++e) {
    const float sx = e == 0 ? 1.f : -1.f;
    const Eigen::Vector3d c = L.eyeball[0].centre.cast<double>();
    const size_t base = g.mesh.positions.size();
    const VertexLabel lab = Label(FaceArea::kEyeball, sx);
    Eigen::Vector3d pole = c + Eigen::Vector3d(0, 0, R);
    pole.x() *= sx;
    AddVertex(pole, Material::kPupil, lab, Attachment::kBone, 0.f);
    for (const Ring& ring : rings) {
      for (int j = 0; j < seg; ++j) {
        const double w = 2.0 * kPi * j / seg;
        Eigen::Vector3d p =
            c + R * Eigen::Vector3d(std::sin(ring.phi) * std::cos(w),
                                    std::sin(ring.phi) * std::sin(w), std::cos(ring.phi));
        // A slightly flattened iris reads better than a perfect sphere.
        if (ring.m != Material::kSclera && ring.phi > 0) p.z() -= 0.25;
        p.x() *= sx;
        AddVertex(p, ring.m, lab, Attachment::kBone, 0.f);
      }
    }
    const Eigen::Vector3f centre = (c.cast<float>().array() * Eigen::Array3f(sx, 1, 1)).matrix();
    auto ring_v = [&](size_t ri, int j) {
      return static_cast<uint32_t>(base + 1 + ri * seg + ((j % seg) + seg) % seg);
    };
    for (int j = 0; j < seg; ++j) {
      const uint32_t a = static_cast<uint32_t>(base), b = ring_v(0, j), d = ring_v(0, j + 1);
      AddOriented(a, b, d, g.mesh.positions[a] - centre);
    }
    for (size_t ri = 0; ri + 1 < rings.size(); ++ri) {
      if (rings[ri].phi == rings[ri + 1].phi) {
        for (int j = 0; j < seg; ++j) g.normal_twins.push_back({ring_v(ri, j), ring_v(ri + 1, j)});
        continue;
      }
      for (int j = 0; j < seg; ++j) {
        const uint32_t a = ring_v(ri, j), b = ring_v(ri, j + 1);
        const uint32_t cc = ring_v(ri + 1, j + 1), d = ring_v(ri + 1, j);
        const Eigen::Vector3f want = g.mesh.positions[a] - centre;
        AddOriented(a, b, cc, want);
        AddOriented(a, cc, d, want);
      }
    }
    // Socket backing behind the eyeball: seen only through the canthi.
    const size_t sbase = g.mesh.positions.size();
    const int srings = 6;
    const VertexLabel slab = Label(FaceArea::kEyeSocket, sx);
    for (int i = 0; i < srings; ++i) {
      const double phi = 0.75 + (2.9 - 0.75) * i / (srings - 1);
      for (int j = 0; j < seg; ++j) {
        const double w = 2.0 * kPi * j / seg;
        Eigen::Vector3d p(14.3 * std::sin(phi) * std::cos(w), 13.2 * std::sin(phi) * std::sin(w),
                          13.2 * std::cos(phi));
        p = p * EyeScale() + c;
        p.x() *= sx;
        const uint32_t v = AddVertex(p, Material::kMouthInterior, slab, Attachment::kBone, 0.f);
        g.mesh.paint[v].w() = 1.f;
      }
    }
    for (int i = 0; i + 1 < srings; ++i) {
      for (int j = 0; j < seg; ++j) {
        auto sv = [&](int ii, int jj) {
          return static_cast<uint32_t>(sbase + ii * seg + ((jj % seg) + seg) % seg);
        };
        const uint32_t a = sv(i, j), b = sv(i, j + 1), cc = sv(i + 1, j + 1), d = sv(i + 1, j);
        const Eigen::Vector3f want = centre - g.mesh.positions[a];
        AddOriented(a, b, cc, want);
        AddOriented(a, cc, d, want);
      }
    }
  }
  const size_t per_eye = (g.mesh.positions.size() - first) / 2;
  for (size_t i = 0; i < per_eye; ++i) {
    g.mirror[first + i] = static_cast<uint32_t>(first + per_eye + i);
    g.mirror[first + per_eye + i] = static_cast<uint32_t>(first + i);
  }
}

}  // namespace mimic::face_build
