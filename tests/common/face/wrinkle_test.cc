// The wrinkle fields the face model hands the renderer (FaceMesh::wrinkle):
// zero at rest, made by the right muscles, kept off the lids, lips and
// eyes, and continuous wherever they show (the renderer differentiates
// them across each triangle; a jump draws a hard edge).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/face/expressions.h"
#include "common/face/face_geometry.h"
#include "common/face/face_model.h"

namespace mimic {
namespace {

FaceModel& DefaultFace() {
  static FaceModel face;
  return face;
}

MotorVector With(std::initializer_list<std::pair<int, float>> controls) {
  MotorVector y = NeutralMotorVector();
  for (const auto& [c, a] : controls) y[c] = a;
  return y;
}

// Counts of vertices with a wrinkle of each sign, per channel.
struct Kinds {
  int forehead = 0, crows_feet = 0, nasolabial = 0, infraorbital = 0;
};

Kinds KindsOf(const FaceMesh& mesh) {
  Kinds k;
  for (const Eigen::Vector4f& w : mesh.wrinkle) {
    k.forehead += w.x() > 0.05f;
    k.crows_feet += w.x() < -0.05f;
    k.nasolabial += w.z() > 0.05f;
    k.infraorbital += w.z() < -0.05f;
  }
  return k;
}

TEST(WrinkleTest, NeutralFaceHasNone) {
  FaceModel& face = DefaultFace();
  face.Settle(NeutralMotorVector());
  const FaceMesh& mesh = face.mesh();
  ASSERT_EQ(mesh.wrinkle.size(), mesh.vertex_count());
  for (const Eigen::Vector4f& w : mesh.wrinkle) {
    EXPECT_EQ(w.x(), 0.f);
    EXPECT_EQ(w.z(), 0.f);
  }
}

TEST(WrinkleTest, EachKindComesFromItsMuscles) {
  FaceModel& face = DefaultFace();
  face.Settle(With({{kFrontalisInnerL, 1.f}, {kFrontalisInnerR, 1.f}}));
  Kinds k = KindsOf(face.mesh());
  EXPECT_GT(k.forehead, 50);
  EXPECT_EQ(k.crows_feet + k.nasolabial + k.infraorbital, 0);

  face.Settle(With({{kOrbicularisOculiL, 1.f}, {kOrbicularisOculiR, 1.f}}));
  k = KindsOf(face.mesh());
  EXPECT_GT(k.crows_feet, 10);
  EXPECT_GT(k.infraorbital, 10);
  EXPECT_EQ(k.forehead + k.nasolabial, 0);

  face.Settle(With({{kZygomaticMajorL, 1.f}, {kZygomaticMajorR, 1.f}}));
  k = KindsOf(face.mesh());
  EXPECT_GT(k.nasolabial, 50);
  EXPECT_GT(k.infraorbital, 10);  // the heaped cheek deepens the furrow
  EXPECT_EQ(k.forehead + k.crows_feet, 0);
}

// Every kind at full depth at once.
const FaceMesh& AllWrinkles() {
  FaceModel& face = DefaultFace();
  MotorVector y = *FindExpression("smile");
  for (int c : {kFrontalisInnerL, kFrontalisInnerR, kFrontalisOuterL, kFrontalisOuterR}) y[c] = 1.f;
  face.Settle(y);
  return face.mesh();
}

TEST(WrinkleTest, NoneOnLidsLipsOrEyes) {
  const FaceMesh& mesh = AllWrinkles();
  const FaceGeometry& g = DefaultFace().geometry();
  for (size_t v = 0; v < mesh.vertex_count(); ++v) {
    const Material m = mesh.materials[v];
    const FaceArea a = g.labels[v].area;
    if ((m == Material::kSkin || m == Material::kBrow) && a != FaceArea::kUpperLid &&
        a != FaceArea::kLowerLid && a != FaceArea::kEyeball &&
        g.attachment[v] == Attachment::kSkin) {
      continue;
    }
    EXPECT_EQ(mesh.wrinkle[v].x(), 0.f) << "vertex " << v << " in " << FaceAreaName(a);
    EXPECT_EQ(mesh.wrinkle[v].z(), 0.f) << "vertex " << v << " in " << FaceAreaName(a);
  }
}

// Within any triangle that shows a crease, the crease distance is a
// distance: it changes along an edge by about the edge's length at most
// (kMaxDistanceSlope: the signed distance to the fold's open curve turns
// a corner just past its ends, where the fold has faded out; a field cut
// off by area would jump to a 100 mm default, ~30x), and the triangle's
// non-zero depths are all of one kind. Lines: one kind per triangle.
constexpr float kMaxDistanceSlope = 1.5f;
TEST(WrinkleTest, FieldsAreContinuousWhereTheyShow) {
  const FaceMesh& mesh = AllWrinkles();
  const std::vector<Eigen::Vector3f>& rest = DefaultFace().geometry().mesh.positions;
  float worst_ratio = 0.f;
  int crease_triangles = 0, mixed_crease = 0, mixed_line = 0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector4f w[3] = {mesh.wrinkle[t[0]], mesh.wrinkle[t[1]], mesh.wrinkle[t[2]]};
    auto mixed = [&](int channel) {
      bool pos = false, neg = false;
      for (const auto& x : w) pos |= x[channel] > 0.f, neg |= x[channel] < 0.f;
      return pos && neg;
    };
    mixed_line += mixed(0);
    mixed_crease += mixed(2);
    if (w[0].z() == 0.f && w[1].z() == 0.f && w[2].z() == 0.f) continue;
    ++crease_triangles;
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = t[e], b = t[(e + 1) % 3];
      const float length = (rest[a] - rest[b]).norm();
      const float jump = std::abs(mesh.wrinkle[a].w() - mesh.wrinkle[b].w());
      worst_ratio = std::max(worst_ratio, jump / std::max(length, 1e-3f));
    }
  }
  std::printf("%d crease triangles, largest distance change %.3f x the edge length\n",
              crease_triangles, worst_ratio);
  EXPECT_GT(crease_triangles, 200);
  EXPECT_LE(worst_ratio, kMaxDistanceSlope);
  EXPECT_EQ(mixed_crease, 0);
  EXPECT_EQ(mixed_line, 0);
}

}  // namespace
}  // namespace mimic
