// The head grid: the skull's cross-sections row by row, the face relief,
// lids, lips, ears and neck (face_builder.h).
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "common/face/face_builder.h"

namespace mimic::face_build {

// Canonical profiles of the default adult head (y in mm, head frame).
extern const Profile kHalfWidth({{-200, 56},
                                 {-150, 54},
                                 {-126, 53},
                                 {-112, 52},
                                 {-100, 57},
                                 {-88, 61},
                                 {-76, 63},
                                 {-60, 65},
                                 {-40, 66},
                                 {-20, 70},
                                 {0, 72},
                                 {20, 73},
                                 {45, 74}});
extern const Profile kFrontZ({{-200, -32},
                              {-128, -33},
                              {-122, -28},
                              {-117, -14},
                              {-112, -1},
                              {-106, 8},
                              {-99, 12},
                              {-90, 12},
                              {-75, 12},
                              {-64, 13},
                              {-50, 14},
                              {-40, 14},
                              {-20, 14},
                              {0, 15},
                              {15, 17},
                              {30, 14},
                              {45, 8}});
extern const Profile kBackZ({{-200, -118},
                             {-125, -118},
                             {-100, -120},
                             {-70, -126},
                             {-40, -148},
                             {-10, -164},
                             {20, -170},
                             {45, -164}});
// Superellipse exponent of the front half: broad face, pointed chin.
extern const Profile kFrontExponent(
    {{-200, 2.0}, {-124, 2.0}, {-108, 1.75}, {-90, 2.1}, {-64, 2.5}, {0, 2.7}, {45, 2.4}});

std::vector<Row> MakeRows() {
  std::vector<Row> rows;
  auto segment = [&](double a, double b, double spacing, bool include_end) {
    const int n = std::max(1, static_cast<int>(std::lround((b - a) / spacing)));
    for (int i = 0; i < n + (include_end ? 1 : 0); ++i) {
      rows.push_back({a + (b - a) * i / n, 1.0, 0.0, false});
    }
  };
  segment(kNeckBottomY, -130, 14.0, false);
  segment(-130, -96, 2.3, false);
  segment(-96, -82, 2.4, false);
  segment(-82, kMouthRowY, 1.7, false);
  segment(kMouthRowY, -46, 1.7, false);
  segment(-46, -10, 2.5, false);
  segment(-10, kEyeRowY, 1.5, false);
  segment(kEyeRowY, 10, 1.6, false);
  segment(10, 30, 1.8, false);
  segment(30, kDomeBaseY, 2.6, false);
  const int dome_rows = 12;
  for (int i = 0; i < dome_rows; ++i) {
    const double psi = 0.5 * kPi * i / dome_rows;
    rows.push_back({kDomeBaseY, std::cos(psi), kDomeBaseY + kDomeHeight * std::sin(psi), true});
  }
  return rows;
}

std::vector<double> MakeColumns(int* front_index) {
  std::vector<double> right;  // theta in (0, pi), increasing
  const double e = 2.7;       // kFrontExponent(0)
  const double step = 2.5;
  const double x_front_max = 62.5;
  for (double x = step; x <= x_front_max + 1e-9; x += step) {
    right.push_back(std::asin(std::pow(x / kRefHalfWidth, e / 2.0)));
  }
  const double last = right.back();
  const int side_cols = 15;
  for (int i = 1; i < side_cols; ++i) right.push_back(last + (kPi - last) * i / side_cols);
  std::vector<double> cols;
  cols.push_back(-kPi);
  for (auto it = right.rbegin(); it != right.rend(); ++it) cols.push_back(-*it);
  *front_index = static_cast<int>(cols.size());
  cols.push_back(0.0);
  for (double t : right) cols.push_back(t);
  return cols;
}

double PiecewiseOffset(const std::vector<std::pair<double, double>>& knots, double x) {
  if (x <= knots.front().first || x >= knots.back().first) return 0.0;
  for (size_t i = 0; i + 1 < knots.size(); ++i) {
    if (x <= knots[i + 1].first) {
      const double t = (x - knots[i].first) / (knots[i + 1].first - knots[i].first);
      return knots[i].second + t * (knots[i + 1].second - knots[i].second);
    }
  }
  return 0.0;
}

void Builder::BuildHeadGrid() {
  rows = MakeRows();
  cols = MakeColumns(&front);
  const int nr = static_cast<int>(rows.size());
  const int nc = static_cast<int>(cols.size());
  for (int r = 0; r < nr; ++r) {
    if (!rows[r].on_dome && rows[r].y_canon == kEyeRowY) eye_row = r;
    if (!rows[r].on_dome && rows[r].y_canon == kMouthRowY) mouth_row = r;
  }
  // Slit corner columns, chosen on the default face so the topology does
  // not depend on the conformation.
  fis_in_col = NearestColumn(rows[eye_row], kEyeX - kFissureInner);
  fis_out_col = NearestColumn(rows[eye_row], kEyeX + kFissureOuter);
  mouth_col = NearestColumn(rows[mouth_row], kMouthHalfWidth);
  auto mirror_col = [&](int k) { return (nc - k) % nc; };
  auto in_fissure = [&](int k) {
    const int kk = k >= front ? k : mirror_col(k);
    return kk > fis_in_col && kk < fis_out_col;
  };
  auto in_mouth = [&](int k) {
    const int kk = k >= front ? k : mirror_col(k);
    return kk < mouth_col;
  };

  // Column warps that put the slit corners exactly where the landmarks
  // say, blended over the rows near each slit.
  const double x_fi = DefaultX(rows[eye_row], fis_in_col) * L.face_width;
  const double x_fo = DefaultX(rows[eye_row], fis_out_col) * L.face_width;
  const std::vector<std::pair<double, double>> eye_warp = {{0.0, 0.0},
                                                           {x_fi, L.fissure_inner_x - x_fi},
                                                           {x_fo, L.fissure_outer_x - x_fo},
                                                           {kRefHalfWidth * L.face_width, 0.0}};
  auto mouth_base_x = [&](int k) { return std::abs(Base(rows[mouth_row], cols[k]).x()); };
  const double x_mc = mouth_base_x(mouth_col);
  const double w_m = std::abs(Base(rows[mouth_row], kPi / 2).x());
  const std::vector<std::pair<double, double>> mouth_warp = {
      {0.0, 0.0}, {x_mc, L.mouth_half_width - x_mc}, {w_m, 0.0}};

  std::vector<uint32_t> id(static_cast<size_t>(nr) * nc);
  std::vector<int64_t> lower_copy(static_cast<size_t>(nr) * nc, -1);

  // Lid margin angles per column (for the closure rotation).
  std::vector<double> beta_up(nc, 0.0), beta_lo(nc, 0.0);

  auto make_point = [&](int r, int k, int slit) -> Eigen::Vector3d {
    // slit: 0 = normal grid vertex, +1 upper copy, -1 lower copy.
    const Row& row = rows[r];
    Eigen::Vector3d p = Base(row, cols[k]);
    const double co = std::cos(cols[k]);
    if (co > 0 && !row.on_dome) {
      const double ax = std::abs(p.x());
      const double sx = p.x() >= 0 ? 1.0 : -1.0;
      const double y = p.y();
      const double ge = 1.0 - Smooth(12.0, 30.0, std::abs(y - kEyeRowY));
      const double gm = 1.0 - Smooth(8.0, 24.0, std::abs(y - L.mouth_y));
      double nx = ax + ge * PiecewiseOffset(eye_warp, ax) + gm * PiecewiseOffset(mouth_warp, ax);
      p.x() = sx * nx;
      // Open the fissure: push the rows above the eye row up, below down.
      const double up = UpperMargin(nx), lo = LowerMargin(nx);
      const double band = FissureBand();
      double ny = y;
      if (r == eye_row && slit == 1) {
        ny = up;
      } else if (r == eye_row && slit == -1) {
        ny = lo;
      } else if (y > 0 && y < band) {
        ny = y + up * (1.0 - y / band);
      } else if (y < 0 && y > -band) {
        ny = y + lo * (1.0 + y / band);
      }
      p.y() = ny;
    }
    if (co > 0) {
      const double f = Smooth(0.2, 0.55, co) * (row.on_dome ? row.dome * row.dome : 1.0);
      p.z() += f * Relief(p.x(), p.y());
      // Eye sockets: blend onto the lid shell near each eye.
      for (int e = 0; e < 2; ++e) {
        const Ellipsoid& sh = L.lid_shell[e];
        const double dx = p.x() - sh.centre.x(), dy = p.y() - sh.centre.y();
        const double rho = std::hypot(dx / SocketHalfWidth(), dy / SocketHalfHeight(dy));
        const double w = 1.0 - Smooth(0.75, 1.2, rho);
        if (w <= 0) continue;
        const double rx = sh.radii.x(), rr = sh.radii.y();
        const double q = rr * rr * (1.0 - (dx / rx) * (dx / rx)) - dy * dy;
        const double zl = q > 0 ? std::sqrt(q) : 0.0;
        const double floor_z =
            (5.5 + 1.5 * Smooth(0.0, 6.0 * EyeScale(), -dx * (e == 0 ? 1 : -1))) * EyeScale();
        p.z() = (1.0 - w) * p.z() + w * std::max(zl, floor_z);
        // Upper-lid crease: a shallow fold where the lid meets the orbit,
        // 0.6 mm deep and ~1.3 mm wide (sigma) so the 1.6-1.8 mm rows sample
        // it smoothly: deeper and narrower, its shadow was jagged and, over a
        // shut lid, darker than the lash line, and dlib read it as the eye.
        if (dy > 0)
          p.z() -=
              0.6 * Gauss(rho - 0.86, 0.12) * Smooth(1.0, 0.55, std::abs(dx) / SocketHalfWidth());
      }
    }
    return p;
  };

  // Pass 1: positions and materials.
  for (int r = 0; r < nr; ++r) {
    for (int k = 0; k < nc; ++k) {
      const int copies =
          ((r == eye_row && in_fissure(k)) || (r == mouth_row && in_mouth(k))) ? 2 : 1;
      for (int cpy = 0; cpy < copies; ++cpy) {
        const int slit = copies == 1 ? 0 : (cpy == 0 ? 1 : -1);
        const Eigen::Vector3d p = make_point(r, k, slit);
        const uint32_t v = AddVertex(p, Material::kSkin, {}, Attachment::kSkin, 0.f);
        if (cpy == 0) {
          id[r * nc + k] = v;
        } else {
          lower_copy[r * nc + k] = v;
        }
      }
    }
  }
  // Poles.
  const Eigen::Vector3d top(0, kDomeBaseY + kDomeHeight,
                            0.5 * (kFrontZ(kDomeBaseY) + kBackZ(kDomeBaseY)));
  const uint32_t top_v = AddVertex(top, Material::kSkin, {}, Attachment::kBone, 0.f);
  const Row& bottom_row = rows.front();
  const Eigen::Vector3d bottom(0, RowY(bottom_row),
                               0.5 * (kFrontZ(kNeckBottomY) + kBackZ(kNeckBottomY)));
  const uint32_t bottom_v = AddVertex(bottom, Material::kSkin, {}, Attachment::kBone, 0.f);

  // Mirror map for the grid.
  for (int r = 0; r < nr; ++r) {
    for (int k = 0; k < nc; ++k) {
      const int m = mirror_col(k);
      g.mirror[id[r * nc + k]] = id[r * nc + m];
      if (lower_copy[r * nc + k] >= 0) {
        g.mirror[lower_copy[r * nc + k]] = static_cast<uint32_t>(lower_copy[r * nc + m]);
      }
    }
  }
  g.mirror[top_v] = top_v;
  g.mirror[bottom_v] = bottom_v;

  // Lid margin angles.
  for (int k = 0; k < nc; ++k) {
    if (!(in_fissure(k))) continue;
    const uint32_t vu = id[eye_row * nc + k];
    const uint32_t vl = static_cast<uint32_t>(lower_copy[eye_row * nc + k]);
    const int e = g.mesh.positions[vu].x() > 0 ? 0 : 1;
    const Eigen::Vector3f cu = g.mesh.positions[vu] - L.lid_shell[e].centre;
    const Eigen::Vector3f cl = g.mesh.positions[vl] - L.lid_shell[e].centre;
    beta_up[k] = std::atan2(cu.y(), cu.z());
    beta_lo[k] = std::atan2(cl.y(), cl.z());
  }

  // Pass 2: labels, materials, attachments, jaw weights, lid angles.
  const float z_pivot = L.jaw_pivot.z();
  for (int r = 0; r < nr; ++r) {
    for (int k = 0; k < nc; ++k) {
      for (int cpy = 0; cpy < 2; ++cpy) {
        const int64_t vv = cpy == 0 ? id[r * nc + k] : lower_copy[r * nc + k];
        if (vv < 0) continue;
        const uint32_t v = static_cast<uint32_t>(vv);
        const Eigen::Vector3d p = g.mesh.positions[v].cast<double>();
        const double co = std::cos(cols[k]);
        const bool below_mouth = r < mouth_row || (r == mouth_row && cpy == 1);
        const bool above_eye = r > eye_row || (r == eye_row && cpy == 0 && in_fissure(k));
        // Lid membership.
        bool lid_upper = false, lid_lower = false;
        double lid_w = 0.0;
        int eye = -1;
        if (co > 0.3 && !rows[r].on_dome) {
          for (int e = 0; e < 2; ++e) {
            const double dx = p.x() - L.eye_x * (e == 0 ? 1 : -1), dy = p.y();
            const double rho = std::hypot(dx / SocketHalfWidth(), dy / SocketHalfHeight(dy));
            const double w = 1.0 - Smooth(0.75, 1.2, rho);
            if (w > lid_w) {
              lid_w = w;
              eye = e;
            }
          }
          if (lid_w > 0.5) {
            if (above_eye || (r == eye_row && !in_fissure(k) && p.y() >= 0)) {
              lid_upper = true;
            } else {
              lid_lower = true;
            }
          }
        }
        const FaceArea area = GridArea(p, co, lid_upper, lid_lower, lid_w);
        g.labels[v] = Label(area, p.x());
        // Material.
        Material m = Material::kSkin;
        if (lid_upper || lid_lower) m = Material::kEyelid;
        if (co > 0.2 && InBrow(p.x(), p.y()) && !lid_upper) m = Material::kBrow;
        const bool lip_row_upper = r >= mouth_row && !(r == mouth_row && cpy == 1);
        if (co > 0.5 && std::abs(p.x()) <= L.mouth_half_width &&
            InLip(p.x(), p.y(), lip_row_upper) && std::abs(p.y() - L.mouth_y) < 13.0)
          m = Material::kLip;
        if (InHair(p.y(), co)) m = Material::kHair;
        g.mesh.materials[v] = m;
        const double far = -100.0;
        // The brow field is continuous wherever skin meets: the renderer
        // evaluates it at pixel centres, which multisampling puts up to half
        // a pixel outside a triangle, and across a jump to `far` that
        // extrapolation crossed the outline and painted brow-coloured dots
        // along the upper lid's edge and at the temples. So the upper lid
        // keeps its real distance (held 2 mm outside the outline: a shut
        // lid never wears brow), and behind the face, where the distance
        // would mirror the brows onto the back of the head, it is held at
        // the value it has at the sides of the face or further out.
        const double brow = BrowDistance(p.x(), p.y());
        // At the sides of the face (cos > 0.2) the distance is -14 mm or less.
        constexpr double kBrowFar = -15.0;
        const double brow_paint =
            co > 0.2 ? (lid_upper ? std::min(brow, -2.0) : brow) : std::min(brow, kBrowFar);
        g.mesh.paint[v] = Eigen::Vector4f(
            static_cast<float>(brow_paint),
            static_cast<float>(co > 0.5 ? LipDistance(p.x(), p.y(), lip_row_upper) : far),
            static_cast<float>(HairDistance(p.y(), co)), 0.f);
        // Jaw weight of the underlying bone.
        const double ax = std::abs(p.x()), y = p.y(), mw = L.mouth_half_width;
        const double line = L.mouth_y + std::max(ax - mw, 0.0) * 0.55;
        const double w_line = Smooth(line + 6.0, line - 12.0, y);
        const double w_in = below_mouth ? 1.0 : 0.0;
        const double t = Smooth(mw - 6.0, mw + 3.0, ax);
        double wj = (1.0 - t) * w_in + t * w_line;
        wj *= Smooth(L.mouth_y - 62.0 * L.jaw_size, L.mouth_y - 46.0 * L.jaw_size, y);
        // Behind the front of the ramus the skin lies over the masseter and
        // the neck rather than on the mandible: it follows the jaw less.
        wj *= Smooth(z_pivot + 5.0, z_pivot + 45.0, p.z());
        if (co < 0.0) wj = 0.0;
        g.jaw_weight[v] = static_cast<float>(wj);
        // Attachment.
        Attachment a = Attachment::kBone;
        if (co > 0.1 && y > L.chin_y - 33.0 && y < 72.0 && !rows[r].on_dome) a = Attachment::kSkin;
        if (area == FaceArea::kEar) a = Attachment::kBone;
        if (lid_upper || lid_lower) {
          a = lid_upper ? Attachment::kUpperLid : Attachment::kLowerLid;
          const Eigen::Vector3d cc = L.lid_shell[eye].centre.cast<double>();
          const double beta = std::atan2(p.y() - cc.y(), p.z() - cc.z());
          // Full closure swings the margin through the fissure's angle in
          // this column; lid skin further from the margin turns less.
          const double delta = in_fissure(k) ? beta_up[k] - beta_lo[k] : 0.0;
          double lambda;
          if (lid_upper) {
            lambda = 1.0 - Smooth(0.0, 0.55, beta - beta_up[k]);
          } else {
            lambda = 1.0 - Smooth(0.0, 0.45, beta_lo[k] - beta);
          }
          if (!in_fissure(k)) lambda = 0.0;
          g.lid_angle[v] = static_cast<float>((lid_upper ? 1.0 : -1.0) * delta * lambda);
          g.eye_of[v] = static_cast<int8_t>(eye);
        }
        g.attachment[v] = a;
      }
    }
  }
  // The columns over each eye's upper socket (FaceGeometry::UpperOrbitColumn).
  for (int k = 0; k < nc; ++k) {
    if (std::cos(cols[k]) <= 0.3) continue;
    const Eigen::Vector3f& base = g.mesh.positions[id[eye_row * nc + k]];
    const int e = base.x() > 0.f ? 0 : 1;
    const double dx = std::abs(base.x() - L.lid_shell[e].centre.x()) / SocketHalfWidth();
    const double fill = 1.0 - Smooth(0.55, 1.0, dx);
    if (fill <= 0.0) continue;
    UpperOrbitColumn column;
    column.fill = static_cast<float>(fill);
    for (int r = eye_row; r < nr && !rows[r].on_dome && rows[r].y_canon <= 30.0; ++r) {
      column.vertices.push_back(id[r * nc + k]);
    }
    g.upper_orbit_columns[e].push_back(std::move(column));
  }
  g.labels[top_v] = Label(FaceArea::kScalp, 0);
  g.mesh.materials[top_v] = Material::kHair;
  g.mesh.paint[top_v] = Eigen::Vector4f(-100.f, -100.f, 100.f, 0.f);
  g.labels[bottom_v] = Label(FaceArea::kNeck, 0);

  // Triangles: quads between rows r and r+1; slit rows use the lower copy
  // for the quads below them.
  auto vid = [&](int r, int k, bool from_below) -> uint32_t {
    const int64_t lc = lower_copy[r * nc + k];
    if (from_below && lc >= 0) return static_cast<uint32_t>(lc);
    return id[r * nc + k];
  };
  for (int r = 0; r + 1 < nr; ++r) {
    for (int k = 0; k < nc; ++k) {
      const int k1 = (k + 1) % nc;
      const uint32_t a = vid(r, k, false), b = vid(r, k1, false);
      const uint32_t cc = vid(r + 1, k1, true), d = vid(r + 1, k, true);
      // Split along the diagonal that keeps the mirror image a mesh of the
      // same kind: alternate by side of the midline.
      const bool right_half = k < front;
      if (right_half) {
        g.mesh.triangles.push_back({a, b, cc});
        g.mesh.triangles.push_back({a, cc, d});
      } else {
        g.mesh.triangles.push_back({a, b, d});
        g.mesh.triangles.push_back({b, cc, d});
      }
    }
  }
  for (int k = 0; k < nc; ++k) {
    const int k1 = (k + 1) % nc;
    g.mesh.triangles.push_back({id[(nr - 1) * nc + k], id[(nr - 1) * nc + k1], top_v});
    g.mesh.triangles.push_back({id[k1], id[k], bottom_v});
  }

  // Landmark vertices.
  g.mouth_corner[0] = id[mouth_row * nc + mouth_col];
  g.mouth_corner[1] = id[mouth_row * nc + mirror_col(mouth_col)];
  g.upper_lip_mid = id[mouth_row * nc + front];
  g.lower_lip_mid = static_cast<uint32_t>(lower_copy[mouth_row * nc + front]);
  L.mouth_corner_z = g.mesh.positions[g.mouth_corner[0]].z();

  // Skin-lattice edges from the grid triangles.
  for (const auto& t : g.mesh.triangles) {
    for (int i = 0; i < 3; ++i) {
      uint32_t a = t[i], b = t[(i + 1) % 3];
      if (a > b) std::swap(a, b);
      g.skin_edges.push_back({a, b});
    }
  }
}

}  // namespace mimic::face_build
