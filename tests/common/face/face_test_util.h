// Measurements the face tests share: how much of a displacement field
// falls inside a region, how far a left control's field is from the mirror
// image of its partner's, whether any skin is inside an eyeball.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "common/face/face_geometry.h"
#include "common/face/face_model.h"

namespace mimic::testing {

using Field3 = std::vector<Eigen::Vector3f>;

inline Field3 Displacement(const FaceModel& face) {
  Field3 d(face.mesh().vertex_count());
  for (size_t v = 0; v < d.size(); ++v) {
    d[v] = face.mesh().positions[v] - face.rest_mesh().positions[v];
  }
  return d;
}

inline double MaxNorm(const Field3& d) {
  double m = 0;
  for (const auto& x : d) m = std::max<double>(m, x.norm());
  return m;
}

// Fraction of the summed displacement magnitude on vertices of `region`.
inline double FractionInRegion(const FaceGeometry& g, const Field3& d, Region region) {
  double in = 0, total = 0;
  for (size_t v = 0; v < d.size(); ++v) {
    const double n = d[v].norm();
    total += n;
    if (g.labels[v].region == region) in += n;
  }
  return total > 0 ? in / total : 0.0;
}

// max_v | d_a(v) - M d_b(mirror(v)) |, M = diag(-1, 1, 1).
inline double MirrorError(const FaceGeometry& g, const Field3& a, const Field3& b) {
  double err = 0;
  for (size_t v = 0; v < a.size(); ++v) {
    Eigen::Vector3f m = b[g.mirror[v]];
    m.x() = -m.x();
    err = std::max<double>(err, (a[v] - m).norm());
  }
  return err;
}

// Smallest eyeball level (1 = on the eyeball surface) over every vertex
// that is not part of an eyeball.
inline double MinEyeballLevel(const FaceGeometry& g, const FaceMesh& mesh) {
  double lowest = 1e9;
  for (size_t v = 0; v < mesh.vertex_count(); ++v) {
    if (g.labels[v].area == FaceArea::kEyeball) continue;
    for (const auto& eye : g.landmarks.eyeball) {
      lowest = std::min<double>(lowest, eye.Level(mesh.positions[v]));
    }
  }
  return lowest;
}

inline bool AllFinite(const FaceMesh& mesh) {
  for (const auto& p : mesh.positions) {
    if (!p.allFinite()) return false;
  }
  for (const auto& n : mesh.normals) {
    if (!n.allFinite()) return false;
  }
  return true;
}

}  // namespace mimic::testing
