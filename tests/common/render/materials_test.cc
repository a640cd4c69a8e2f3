// Material looks and the lash line: every material has a distinct colour,
// the lid margin (and only it) is the lash line, and the lids are darkened
// in a band along it, wider on the upper lid than on the lower; the lips
// are darkened along the mouth's slit (the oral fissure) and nowhere else.
#include "common/render/materials.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "common/face/face_model.h"

namespace mimic {
namespace {

TEST(MaterialsTest, EveryMaterialHasItsOwnColour) {
  std::set<std::tuple<int, int, int>> colours;
  for (const MaterialLook& look : MaterialLooks()) {
    colours.insert({look.albedo.r, look.albedo.g, look.albedo.b});
  }
  EXPECT_EQ(colours.size(), static_cast<size_t>(Material::kCount));
}

TEST(MaterialsTest, SrgbConversionHitsEndpointsAndIsMonotonic) {
  EXPECT_FLOAT_EQ(SrgbToLinear({0, 0, 0}).x(), 0.0f);
  EXPECT_NEAR(SrgbToLinear({255, 255, 255}).y(), 1.0f, 1e-6f);
  EXPECT_NEAR(SrgbToLinear({188, 0, 0}).x(), 0.5f, 0.01f);  // sRGB 188 ≈ half the light
  EXPECT_LT(SrgbToLinear({100, 0, 0}).x(), SrgbToLinear({101, 0, 0}).x());
}

// A strip of lid quads: row 0 is the free margin (a boundary), the last
// row is skin. The lid runs up from its margin (an upper lid), or down
// (y_step < 0: a lower lid). The strip's ends are boundaries too, so the
// band tests look at its middle column of a wide strip.
FaceMesh LidStrip(Material beyond_margin, int rows = 4, float y_step = 1.0f, int cols = 4) {
  FaceMesh m;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      m.positions.push_back(Eigen::Vector3f(c, r * y_step, 0));
      m.normals.push_back(Eigen::Vector3f::UnitZ());
      m.materials.push_back(r == rows - 1 ? Material::kSkin : Material::kEyelid);
    }
  }
  for (int r = 0; r + 1 < rows; ++r) {
    for (int c = 0; c + 1 < cols; ++c) {
      const uint32_t a = r * cols + c, b = a + 1, d = a + cols, e = d + 1;
      m.triangles.push_back({a, b, e});
      m.triangles.push_back({a, e, d});
    }
  }
  if (beyond_margin != Material::kEyelid) {
    // Close the margin with a row of eye surface below row 0.
    for (int c = 0; c < cols; ++c) {
      m.positions.push_back(Eigen::Vector3f(c, -y_step, 0));
      m.normals.push_back(Eigen::Vector3f::UnitZ());
      m.materials.push_back(beyond_margin);
    }
    const uint32_t base = rows * cols;
    for (int c = 0; c + 1 < cols; ++c) {
      const uint32_t a = base + c, b = a + 1, d = c, e = c + 1;
      m.triangles.push_back({a, b, e});
      m.triangles.push_back({a, e, d});
    }
  }
  return m;
}

TEST(MaterialsTest, LashLineIsTheLidsFreeMarginOnly) {
  const FaceMesh m = LidStrip(Material::kEyelid);
  const std::vector<float> w = LashLineWeights(m);
  // Bottom row (free edge) is lash; the middle rows' interior is not.
  for (int c = 0; c < 4; ++c) EXPECT_EQ(w[c], 1.0f) << c;
  EXPECT_EQ(w[4 + 1], 0.0f);
  EXPECT_EQ(w[4 + 2], 0.0f);
  // Skin is never lash, even on a boundary.
  for (int c = 0; c < 4; ++c) EXPECT_EQ(w[12 + c], 0.0f);
}

TEST(MaterialsTest, LidTouchingTheEyeIsLashEvenWhenNotABoundary) {
  const FaceMesh m = LidStrip(Material::kSclera);
  const std::vector<float> w = LashLineWeights(m);
  for (int c = 0; c < 4; ++c) EXPECT_EQ(w[c], 1.0f) << c;
  EXPECT_EQ(w[4 + 1], 0.0f);
}

TEST(MaterialsTest, UpperLashBandDarkensTheLidAndFadesAwayFromTheMargin) {
  const int rows = static_cast<int>(kUpperLashProfile.size()) + 2;
  const int cols = 2 * rows + 1, mid = rows;
  const FaceMesh m = LidStrip(Material::kEyelid, rows, 1.0f, cols);
  const std::vector<float> w = LashBandWeights(m);
  for (size_t r = 0; r < kUpperLashProfile.size(); ++r) {
    EXPECT_FLOAT_EQ(w[cols * r + mid], kUpperLashProfile[r]) << "row " << r;
    EXPECT_GT(w[cols * r + mid], 0.0f) << "row " << r;
    if (r > 0) {
      EXPECT_LE(w[cols * r + mid], w[cols * (r - 1) + mid]) << "row " << r;
    }
  }
  const auto s = MakeSurfaceAttributes(m);
  const size_t last = cols * (kUpperLashProfile.size() - 1) + mid;
  EXPECT_LT(s[mid].albedo[0], s[last].albedo[0]);
  // Beyond the band the lid is plain lid.
  const size_t beyond = cols * kUpperLashProfile.size() + mid;
  EXPECT_EQ(w[beyond], 0.0f);
  EXPECT_FLOAT_EQ(s[beyond].albedo[0], SrgbToLinear(LookOf(Material::kEyelid).albedo).x());
}

TEST(MaterialsTest, LowerLashLineIsNarrowerAndLighterThanTheUpper) {
  const int rows = 6, cols = 13, mid = 6;
  const FaceMesh upper = LidStrip(Material::kEyelid, rows, 1.0f, cols);
  const FaceMesh lower = LidStrip(Material::kEyelid, rows, -1.0f, cols);
  const std::vector<float> wu = LashBandWeights(upper), wl = LashBandWeights(lower);
  EXPECT_FLOAT_EQ(wl[mid], kLowerLashProfile[0]);
  EXPECT_LT(wl[mid], wu[mid]);
  float sum_upper = 0, sum_lower = 0;
  for (int r = 0; r < rows; ++r) sum_upper += wu[cols * r + mid], sum_lower += wl[cols * r + mid];
  EXPECT_LT(sum_lower, sum_upper);
}

}  // namespace
}  // namespace mimic

namespace mimic {
namespace {

// On the real face both lids of both eyes get a lash line, and it is a line:
// a minority of the lid vertices.
TEST(MaterialsTest, DefaultFaceHasALashLineOnEachEyeOnly) {
  const FaceModel model;
  const FaceMesh& mesh = model.rest_mesh();
  const std::vector<float> w = LashLineWeights(mesh);
  int lid = 0, lash_left = 0, lash_right = 0;
  for (size_t i = 0; i < mesh.vertex_count(); ++i) {
    if (mesh.materials[i] != Material::kEyelid) {
      EXPECT_EQ(w[i], 0.0f) << "vertex " << i << " is not lid but has lash";
      continue;
    }
    ++lid;
    if (w[i] > 0) ++(mesh.positions[i].x() > 0 ? lash_left : lash_right);
  }
  EXPECT_GT(lash_left, 4);
  EXPECT_EQ(lash_left, lash_right) << "the mesh is mirror-symmetric";
  EXPECT_LT(lash_left + lash_right, lid / 2);
}

TEST(MaterialsTest, DefaultFaceHasADarkOralFissureAlongTheMouthsSlitOnly) {
  const FaceModel model;
  const FaceMesh& mesh = model.rest_mesh();
  const std::vector<float> w = FissureBandWeights(mesh);
  ASSERT_EQ(w.size(), mesh.vertex_count());
  int margin_left = 0, margin_right = 0, band = 0;
  float x_min = 1e9f, x_max = -1e9f, y_min = 1e9f, y_max = -1e9f;
  for (size_t i = 0; i < mesh.vertex_count(); ++i) {
    if (w[i] == 0.0f) continue;
    ++band;
    EXPECT_NE(mesh.materials[i], Material::kEyelid) << "vertex " << i;
    EXPECT_GT(mesh.paint[i].y(), -kFissureReachMm) << "vertex " << i << " is off the lips";
    const Eigen::Vector3f& p = mesh.positions[i];
    x_min = std::min(x_min, p.x());
    x_max = std::max(x_max, p.x());
    y_min = std::min(y_min, p.y());
    y_max = std::max(y_max, p.y());
    if (w[i] == kFissureProfile[0] && std::abs(p.x()) > 1e-3f) ++(p.x() > 0 ? margin_left : margin_right);
  }
  EXPECT_GT(margin_left, 4);
  EXPECT_EQ(margin_left, margin_right) << "the mesh is mirror-symmetric";
  EXPECT_GT(band, margin_left + margin_right) << "the band fades over more than one row";
  // Across the mouth, and a thin band: a few mm of lip above and below the
  // slit, not the lips' outline.
  EXPECT_GT(x_max - x_min, 30.0f);
  EXPECT_LT(y_max - y_min, 10.0f);
}

TEST(MaterialsTest, AMeshWithoutPaintFieldsHasNoFissure) {
  const FaceMesh m = LidStrip(Material::kSclera);
  const std::vector<float> w = FissureBandWeights(m);
  for (float v : w) EXPECT_EQ(v, 0.0f);
}

}  // namespace
}  // namespace mimic
