#include "common/face/face_geometry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <utility>
#include <vector>

#include "common/face/muscles.h"
#include "tests/common/face/face_test_util.h"

namespace mimic {
namespace {

// How far a lid's kinematic vertices may lag the eye centre in the mean
// (mm): they are head-grid vertices picked by the socket's footprint, on
// columns fixed at the default head (their extent moves a column at a
// time, 1.5-1.8 mm here).
constexpr double kPartShiftToleranceMm = 1.0;

constexpr float kSymmetryToleranceMm = 1e-3f;

const FaceGeometry& Default() {
  static const FaceGeometry g = BuildFaceGeometry({});
  return g;
}

float Extent(const FaceGeometry& g, int axis, bool max) {
  float e = max ? -1e9f : 1e9f;
  for (const auto& p : g.mesh.positions) e = max ? std::max(e, p[axis]) : std::min(e, p[axis]);
  return e;
}

TEST(FaceGeometryTest, HasAtLeast1500SurfaceVertices) {
  const auto& g = Default();
  int free_nodes = 0;
  for (Attachment a : g.attachment) free_nodes += a == Attachment::kSkin;
  std::printf("default face: %zu vertices, %zu triangles, %d free skin nodes\n",
              g.mesh.vertex_count(), g.mesh.triangles.size(), free_nodes);
  EXPECT_GE(g.mesh.vertex_count(), 1500u);
  EXPECT_GT(free_nodes, 1000);
}

TEST(FaceGeometryTest, PerVertexArraysAgreeInSize) {
  const auto& g = Default();
  const size_t n = g.mesh.vertex_count();
  EXPECT_EQ(g.mesh.normals.size(), n);
  EXPECT_EQ(g.mesh.materials.size(), n);
  EXPECT_EQ(g.labels.size(), n);
  EXPECT_EQ(g.attachment.size(), n);
  EXPECT_EQ(g.mirror.size(), n);
  EXPECT_EQ(g.jaw_weight.size(), n);
  for (const auto& t : g.mesh.triangles) {
    for (uint32_t v : t) ASSERT_LT(v, n);
    EXPECT_TRUE(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
  }
}

TEST(FaceGeometryTest, MirrorMapsEveryVertexOntoItsReflection) {
  const auto& g = Default();
  for (size_t v = 0; v < g.mesh.vertex_count(); ++v) {
    const uint32_t m = g.mirror[v];
    ASSERT_EQ(g.mirror[m], v) << "mirror is not an involution at " << v;
    Eigen::Vector3f r = g.mesh.positions[v];
    r.x() = -r.x();
    EXPECT_LT((g.mesh.positions[m] - r).norm(), kSymmetryToleranceMm) << "vertex " << v;
    EXPECT_EQ(g.mesh.materials[m], g.mesh.materials[v]);
    EXPECT_EQ(g.labels[m].area, g.labels[v].area);
    EXPECT_EQ(g.attachment[m], g.attachment[v]);
  }
}

TEST(FaceGeometryTest, NormalsAreUnitAndPointOutOfTheFaceFront) {
  const auto& g = Default();
  for (const auto& n : g.mesh.normals) EXPECT_NEAR(n.norm(), 1.0f, 1e-4f);
  // The tip of the nose and the forehead look at the camera (+z).
  int nose = 0, forehead = 0;
  for (size_t v = 0; v < g.mesh.vertex_count(); ++v) {
    const auto& p = g.mesh.positions[v];
    if (std::abs(p.x()) < 1.f && g.labels[v].area == FaceArea::kForehead && p.y() > 40) {
      EXPECT_GT(g.mesh.normals[v].z(), 0.5f);
      ++forehead;
    }
    if (std::abs(p.x()) < 1.f && std::abs(p.y() - g.landmarks.nose_tip_y) < 2.f && p.z() > 30.f) {
      EXPECT_GT(g.mesh.normals[v].z(), 0.5f);
      ++nose;
    }
  }
  EXPECT_GT(nose, 0);
  EXPECT_GT(forehead, 0);
}

TEST(FaceGeometryTest, HasHumanAdultProportions) {
  const auto& g = Default();
  const float width = Extent(g, 0, true) - Extent(g, 0, false);
  EXPECT_GT(width, 140.f);  // bizygomatic/parietal width plus ears
  EXPECT_LT(width, 185.f);
  EXPECT_NEAR(2.f * g.landmarks.eye_x, 63.f, 1.f);  // interpupillary distance
  const float top = Extent(g, 1, true);
  EXPECT_NEAR(top - g.landmarks.chin_y, 215.f, 20.f);  // vertex to chin
  const float depth = Extent(g, 2, true) - Extent(g, 2, false);
  EXPECT_NEAR(depth, 205.f, 20.f);  // nose tip to back of head
  EXPECT_NEAR(2.f * g.landmarks.mouth_half_width, 50.f, 1.f);
}

TEST(FaceGeometryTest, EveryMaterialTheRendererShadesIsPresent) {
  std::set<Material> seen(Default().mesh.materials.begin(), Default().mesh.materials.end());
  for (Material m : {Material::kSkin, Material::kLip, Material::kBrow, Material::kSclera,
                     Material::kIris, Material::kPupil, Material::kTeeth, Material::kMouthInterior,
                     Material::kEyelid, Material::kHair}) {
    EXPECT_TRUE(seen.count(m)) << "material " << static_cast<int>(m);
  }
}

TEST(FaceGeometryTest, RegionsHaveBothSidesAndTheMidline) {
  const auto& g = Default();
  std::set<std::pair<Region, Side>> seen;
  std::set<FaceArea> areas;
  for (const auto& l : g.labels) {
    seen.insert({l.region, l.side});
    areas.insert(l.area);
    EXPECT_EQ(l.region, RegionOfArea(l.area));
  }
  for (Region r : {Region::kBrows, Region::kEyes, Region::kMouth}) {
    EXPECT_TRUE(seen.count({r, Side::kLeft})) << RegionName(r);
    EXPECT_TRUE(seen.count({r, Side::kRight})) << RegionName(r);
  }
  EXPECT_TRUE(seen.count({Region::kMouth, Side::kMidline}));
  EXPECT_EQ(areas.size(), static_cast<size_t>(FaceArea::kCount));
}

TEST(FaceGeometryTest, LeftSideIsPositiveX) {
  const auto& g = Default();
  for (size_t v = 0; v < g.mesh.vertex_count(); ++v) {
    if (g.labels[v].side == Side::kLeft) {
      EXPECT_GT(g.mesh.positions[v].x(), 0.f);
    }
    if (g.labels[v].side == Side::kRight) {
      EXPECT_LT(g.mesh.positions[v].x(), 0.f);
    }
  }
}

TEST(FaceGeometryTest, EyeballsHaveIrisAndPupilInFront) {
  const auto& g = Default();
  for (size_t v = 0; v < g.mesh.vertex_count(); ++v) {
    const Material m = g.mesh.materials[v];
    if (m != Material::kPupil && m != Material::kIris) continue;
    const auto& eye = g.landmarks.eyeball[g.mesh.positions[v].x() > 0 ? 0 : 1];
    const Eigen::Vector3f rel = g.mesh.positions[v] - eye.centre;
    EXPECT_GT(rel.z(), 10.f);
    EXPECT_LT(std::hypot(rel.x(), rel.y()), m == Material::kPupil ? 2.5f : 6.1f);
  }
}

TEST(FaceGeometryTest, MouthIsARealOpeningBetweenSeparateLips) {
  const auto& g = Default();
  // The lips' midline vertices coincide at rest but are distinct vertices
  // that share no triangle, and the lower one rides on the jaw.
  EXPECT_NE(g.upper_lip_mid, g.lower_lip_mid);
  EXPECT_LT((g.mesh.positions[g.upper_lip_mid] - g.mesh.positions[g.lower_lip_mid]).norm(), 1.f);
  for (const auto& t : g.mesh.triangles) {
    const bool has_u =
        t[0] == g.upper_lip_mid || t[1] == g.upper_lip_mid || t[2] == g.upper_lip_mid;
    const bool has_l =
        t[0] == g.lower_lip_mid || t[1] == g.lower_lip_mid || t[2] == g.lower_lip_mid;
    EXPECT_FALSE(has_u && has_l);
  }
  EXPECT_GT(g.jaw_weight[g.lower_lip_mid], 0.9f);
  EXPECT_LT(g.jaw_weight[g.upper_lip_mid], 0.1f);
}

// The renderer thresholds the interpolated brow distance per pixel and,
// with multisampling, evaluates it up to half a pixel outside a triangle:
// across a jump the extrapolation crosses the outline and paints brow
// where there is none (with the upper lid held at -100 beside skin a few
// mm outside the outline: dots along the lid's edge, 64.6 mm per mm). Near
// the outline the field changes along an edge no faster than its own slope
// (the brow's outline curves and tapers: 1.38 mm per mm).
TEST(FaceGeometryTest, TheBrowPaintFieldHasNoJumps) {
  constexpr float kBrowNearMm = 20.f;
  constexpr double kBrowMaxRate = 2.0;
  const auto& g = Default();
  double worst = 0.0;
  for (const auto& t : g.mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = t[k], b = t[(k + 1) % 3];
      // The head's own skin (the eyes, teeth and mouth bag are apart).
      auto skin = [&](uint32_t v) {
        const Material m = g.mesh.materials[v];
        return m != Material::kSclera && m != Material::kIris && m != Material::kPupil &&
               m != Material::kTeeth && m != Material::kMouthInterior;
      };
      if (!skin(a) || !skin(b)) continue;
      // Far from the outline no extrapolation reaches it.
      if (std::max(g.mesh.paint[a].x(), g.mesh.paint[b].x()) < -kBrowNearMm) continue;
      const double length = (g.mesh.positions[a] - g.mesh.positions[b]).norm();
      const double change = std::abs(g.mesh.paint[a].x() - g.mesh.paint[b].x());
      if (length > 1e-6) worst = std::max(worst, change / length);
    }
  }
  std::printf("brow distance: at most %.2f mm per mm along a mesh edge\n", worst);
  EXPECT_LE(worst, kBrowMaxRate);
}

TEST(FaceGeometryTest, ConformationChangesShapeButNotTopology) {
  const auto& base = Default();
  const Conformation variants[] = {
      {0.8f, 1.f, 1.f, 1.f, 1.f}, {1.2f, 1.f, 1.f, 1.f, 1.f}, {1.f, 0.8f, 1.f, 1.f, 1.f},
      {1.f, 1.2f, 1.f, 1.f, 1.f}, {1.f, 1.f, 0.8f, 1.f, 1.f}, {1.f, 1.f, 1.2f, 1.f, 1.f},
      {1.f, 1.f, 1.f, 0.8f, 1.f}, {1.f, 1.f, 1.f, 1.2f, 1.f}, {1.f, 1.f, 1.f, 1.f, 0.8f},
      {1.f, 1.f, 1.f, 1.f, 1.2f}, {.eye_size = 0.8f},         {.eye_size = 1.2f},
      {.lip_thickness = 0.8f},    {.lip_thickness = 1.2f},    {.brow_height = 0.8f},
      {.brow_height = 1.2f}};
  // The lips' thickness and the brows' height move the relief and the
  // painted outlines more than the grid: the lips' bulge and the brow ridge
  // move 2-2.5 mm.
  auto least_move = [](const Conformation& c) {
    return c.lip_thickness != 1.f || c.brow_height != 1.f ? 1.5 : 3.0;
  };
  for (const auto& c : variants) {
    const FaceGeometry g = BuildFaceGeometry(c);
    ASSERT_EQ(g.mesh.vertex_count(), base.mesh.vertex_count());
    ASSERT_EQ(g.mesh.triangles, base.mesh.triangles);
    double moved = 0;
    for (size_t v = 0; v < g.mesh.vertex_count(); ++v) {
      moved = std::max<double>(moved, (g.mesh.positions[v] - base.mesh.positions[v]).norm());
      Eigen::Vector3f r = g.mesh.positions[v];
      r.x() = -r.x();
      ASSERT_LT((g.mesh.positions[g.mirror[v]] - r).norm(), kSymmetryToleranceMm);
    }
    EXPECT_GT(moved, least_move(c)) << "conformation had no visible effect";
  }
  const FaceGeometry wide = BuildFaceGeometry({1.f, 1.2f, 1.f, 1.2f, 1.f});
  EXPECT_NEAR(wide.landmarks.eye_x, 1.2f * base.landmarks.eye_x, 1e-3f);
  EXPECT_NEAR(wide.mesh.positions[wide.mouth_corner[0]].x(),
              1.2f * base.mesh.positions[base.mouth_corner[0]].x(), 0.5f);
}

// Eye size scales the fissure about the eye centre, lip thickness the
// vermilion's height and brow height lifts the brows: what the shape fit
// reads on the person's landmarks (eye corners, lip edges, brow points).
TEST(FaceGeometryTest, EyeSizeLipThicknessAndBrowHeightDoWhatTheySay) {
  const auto& base = Default();
  // The vermilion's height at the midline (mm): where the lip outline
  // (paint y > 0 inside) crosses the midline column above and below the
  // slit, between vertices linearly; and the mean height of a material.
  auto vermilion = [](const FaceGeometry& g) {
    std::vector<std::pair<float, float>> column;  // (y, lip distance)
    for (size_t v = 0; v < g.mesh.vertex_count(); ++v) {
      const Eigen::Vector3f& p = g.mesh.positions[v];
      const FaceArea area = g.labels[v].area;
      if (area == FaceArea::kTeeth || area == FaceArea::kMouthInterior) continue;
      if (std::abs(p.x()) < 0.01f && p.z() > 0.f && std::abs(p.y() - g.landmarks.mouth_y) < 20.f)
        column.emplace_back(p.y(), g.mesh.paint[v].y());
    }
    std::sort(column.begin(), column.end());
    float lo = 0.f, hi = 0.f;
    for (size_t i = 0; i + 1 < column.size(); ++i) {
      const auto [y0, d0] = column[i];
      const auto [y1, d1] = column[i + 1];
      if ((d0 > 0.f) == (d1 > 0.f)) continue;
      const float y = y0 + (y1 - y0) * d0 / (d0 - d1);
      (d1 > 0.f ? lo : hi) = y;
    }
    return hi - lo;
  };
  auto mean_y = [](const FaceGeometry& g, Material m) {
    double sum = 0;
    int n = 0;
    for (size_t v = 0; v < g.mesh.vertex_count(); ++v) {
      if (g.mesh.materials[v] != m) continue;
      sum += g.mesh.positions[v].y();
      ++n;
    }
    return sum / n;
  };
  for (float s : {0.8f, 1.2f}) {
    const FaceGeometry eyes = BuildFaceGeometry({.eye_size = s});
    const FaceLandmarks& l = eyes.landmarks;
    const FaceLandmarks& b = base.landmarks;
    EXPECT_NEAR(l.fissure_outer_x - l.fissure_inner_x, s * (b.fissure_outer_x - b.fissure_inner_x),
                1e-3f);
    EXPECT_NEAR(l.eyeball[0].radii.x(), s * b.eyeball[0].radii.x(), 1e-4f);
    EXPECT_NEAR(l.eye_x, b.eye_x, 1e-6f) << "the eye scales about its centre";

    const FaceGeometry lips = BuildFaceGeometry({.lip_thickness = s});
    const float lip = vermilion(lips), lip1 = vermilion(base);
    EXPECT_NEAR(lip / lip1, s, 0.03) << "vermilion " << lip << " mm against " << lip1;

    const FaceGeometry brows = BuildFaceGeometry({.brow_height = s});
    EXPECT_NEAR(mean_y(brows, Material::kBrow) - mean_y(base, Material::kBrow), (s - 1.f) * 18.f,
                1.0);
  }
}

// The eye is one part: with the eyes' spacing the eyeball, the lids (their
// kinematic vertices and the lid shell they turn on), the fissure's ends
// and orbicularis oculi all move by the eye centre's shift; with the eye's
// size they scale about that centre. Nothing of the eye stays behind for
// the lids to slide over (the shape fit's eye spacing, docs/appearance.md).
TEST(FaceGeometryTest, EyeballsLidsAndLidMuscleMoveTogetherWithTheEyes) {
  const auto& base = Default();
  // The left eye's (+x) vertices of one kind: the eyeball's (sclera, iris,
  // pupil) or one lid's kinematic ones; their mean x, their mean distance
  // from the eye centre in x and their x extent.
  struct Part {
    double mean = 0, spread = 0, lo = 1e9, hi = -1e9;
  };
  auto part = [](const FaceGeometry& g, int kind) {
    Part p;
    int n = 0;
    for (size_t v = 0; v < g.mesh.vertex_count(); ++v) {
      const float x = g.mesh.positions[v].x();
      if (x <= 0) continue;
      const Material m = g.mesh.materials[v];
      const bool eyeball = m == Material::kSclera || m == Material::kIris || m == Material::kPupil;
      const bool in = kind == 0   ? eyeball
                      : kind == 1 ? g.eye_of[v] == 0 && g.attachment[v] == Attachment::kUpperLid
                                  : g.eye_of[v] == 0 && g.attachment[v] == Attachment::kLowerLid;
      if (!in) continue;
      p.mean += x;
      p.spread += std::abs(x - g.landmarks.eye_x);
      p.lo = std::min<double>(p.lo, x);
      p.hi = std::max<double>(p.hi, x);
      ++n;
    }
    p.mean /= std::max(n, 1);
    p.spread /= std::max(n, 1);
    return p;
  };
  auto oculi = [](const FaceGeometry& g) {
    return BuildMuscles(g.landmarks)[kOrbicularisOculiL].sphincter.at(0);
  };
  const FaceLandmarks& b = base.landmarks;
  for (float s : {0.8f, 0.9f, 1.1f, 1.2f}) {
    const FaceGeometry g = BuildFaceGeometry({.eye_spacing = s});
    const FaceLandmarks& l = g.landmarks;
    const float shift = l.eye_x - b.eye_x;
    EXPECT_NEAR(shift, (s - 1.f) * b.eye_x, 1e-4f);
    EXPECT_NEAR(l.eyeball[0].centre.x() - b.eyeball[0].centre.x(), shift, 1e-4f);
    EXPECT_NEAR(l.lid_shell[0].centre.x() - b.lid_shell[0].centre.x(), shift, 1e-4f);
    EXPECT_NEAR(l.fissure_inner_x - b.fissure_inner_x, shift, 1e-4f);
    EXPECT_NEAR(l.fissure_outer_x - b.fissure_outer_x, shift, 1e-4f);
    EXPECT_NEAR(oculi(g).centre.x() - oculi(base).centre.x(), shift, 1e-4f);
    // The eyeball is one rigid part; the lids' vertices, picked on the
    // grid, follow in the mean.
    const Part ball = part(g, 0), ball1 = part(base, 0);
    EXPECT_NEAR(ball.lo - ball1.lo, shift, 1e-3) << "spacing " << s;
    EXPECT_NEAR(ball.hi - ball1.hi, shift, 1e-3) << "spacing " << s;
    for (int kind = 1; kind < 3; ++kind) {
      EXPECT_NEAR(part(g, kind).mean - part(base, kind).mean, shift, kPartShiftToleranceMm)
          << "spacing " << s << (kind == 1 ? ", upper lid" : ", lower lid");
    }
  }
  for (float s : {0.8f, 1.2f}) {
    const FaceGeometry g = BuildFaceGeometry({.eye_size = s});
    const double c = b.eye_x;
    const Part ball = part(g, 0), ball1 = part(base, 0);
    // (The eyeball's extent scales to 0.04 mm: its rings are not all
    // lengths times the size.)
    EXPECT_NEAR(ball.lo - c, s * (ball1.lo - c), 0.1) << "size " << s;
    EXPECT_NEAR(ball.hi - c, s * (ball1.hi - c), 0.1) << "size " << s;
    for (int kind = 1; kind < 3; ++kind) {
      EXPECT_NEAR(part(g, kind).spread, s * part(base, kind).spread, kPartShiftToleranceMm)
          << "size " << s << (kind == 1 ? ", upper lid" : ", lower lid");
    }
    EXPECT_NEAR(oculi(g).semi_x, s * oculi(base).semi_x, 1e-4f);
  }
}

}  // namespace
}  // namespace mimic
