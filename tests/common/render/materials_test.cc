// Material looks and the lash line: every material has a distinct colour,
// and the lid margin (and only it) is darkened.
#include "common/render/materials.h"

#include <gtest/gtest.h>

#include <set>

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

// A strip of lid quads: row 0 is the free margin (a boundary), row 2 is
// attached to skin on the far side.
FaceMesh LidStrip(Material beyond_margin) {
  FaceMesh m;
  const int cols = 4;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < cols; ++c) {
      m.positions.push_back(Eigen::Vector3f(c, r, 0));
      m.normals.push_back(Eigen::Vector3f::UnitZ());
      m.materials.push_back(r == 3 ? Material::kSkin : Material::kEyelid);
    }
  }
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c + 1 < cols; ++c) {
      const uint32_t a = r * cols + c, b = a + 1, d = a + cols, e = d + 1;
      m.triangles.push_back({a, b, e});
      m.triangles.push_back({a, e, d});
    }
  }
  if (beyond_margin != Material::kEyelid) {
    // Close the margin with a row of eye surface below row 0.
    for (int c = 0; c < cols; ++c) {
      m.positions.push_back(Eigen::Vector3f(c, -1, 0));
      m.normals.push_back(Eigen::Vector3f::UnitZ());
      m.materials.push_back(beyond_margin);
    }
    const uint32_t base = 4 * cols;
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

TEST(MaterialsTest, LashVerticesAreDarkerThanPlainLid) {
  const FaceMesh m = LidStrip(Material::kEyelid);
  const auto s = MakeSurfaceAttributes(m);
  EXPECT_LT(s[0].albedo[0], s[5].albedo[0]);
  EXPECT_FLOAT_EQ(s[5].albedo[0], SrgbToLinear(LookOf(Material::kEyelid).albedo).x());
}

}  // namespace
}  // namespace mimic
