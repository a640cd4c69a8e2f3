// Static behaviour of the face: what each control does once settled.
#include "common/face/face_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "common/face/expressions.h"
#include "common/face/face_geometry.h"
#include "tests/common/face/face_test_util.h"

namespace mimic {
namespace {

using testing::Displacement;
using testing::Field3;
using testing::FractionInRegion;
using testing::MaxNorm;
using testing::MinEyeballLevel;
using testing::MirrorError;

constexpr double kMinRegionFraction = 0.90;
constexpr double kMirrorTolerance = 0.01;  // of the largest displacement
constexpr double kVisibleMm = 2.0;         // every control moves something this much
constexpr double kSmileMinMm = 8.0, kSmileMaxMm = 15.0;
constexpr float kUpperLipMm = 6.6f;  // the vermilion's height at the midline
// Shut, no vertex between the lash line and the brow faces down more
// steeply than this (normal's y; measured -0.53 at the nasal end of the
// socket, -0.13 to -0.42 elsewhere; without the fill -0.72 to -0.93).
constexpr float kShutLidLowestNormalY = -0.6f;

FaceModel& DefaultFace() {
  static FaceModel face;
  return face;
}

std::string Name(int c) { return std::string(Info(c).name); }

// Height of the left fissure at the eye's centre line: the lowest upper-lid
// point above the highest lower-lid one (mm; 0 or less when shut).
double LeftFissureHeight(const FaceGeometry& g, const FaceMesh& mesh) {
  double top = -1e9, bottom = 1e9;
  for (size_t v = 0; v < mesh.vertex_count(); ++v) {
    if (g.eye_of[v] != 0) continue;
    const float dx = mesh.positions[v].x() - g.landmarks.eye_x;
    if (std::abs(dx) > 1.5f) continue;
    const float y = mesh.positions[v].y();
    if (g.attachment[v] == Attachment::kUpperLid) bottom = std::min<double>(bottom, y);
    if (g.attachment[v] == Attachment::kLowerLid) top = std::max<double>(top, y);
  }
  return bottom - top;
}

// The properties every valid face must have, for any conformation.
void ExpectValidFace(const FaceModel& face, const std::string& what, bool print = false) {
  const FaceGeometry& g = face.geometry();
  std::vector<Field3> fields(kNumMuscles);
  for (int c = 0; c < kNumMuscles; ++c) fields[c] = face.MuscleDisplacementField(c);
  for (int c = 0; c < kNumMuscles; ++c) {
    const Field3& d = fields[c];
    EXPECT_GE(MaxNorm(d), kVisibleMm) << what << ": " << Name(c) << " is (nearly) a no-op";
    EXPECT_GE(FractionInRegion(g, d, Info(c).region), kMinRegionFraction)
        << what << ": " << Name(c) << " moves too much outside the " << RegionName(Info(c).region);
    const double err = MirrorError(g, d, fields[Info(c).mirror]);
    EXPECT_LE(err, kMirrorTolerance * MaxNorm(d)) << what << ": " << Name(c);
    if (print) {
      std::printf("%-28s max %6.2f mm  in %-5s %5.1f %%  mirror error %.2g mm\n", Name(c).c_str(),
                  MaxNorm(d), RegionName(Info(c).region),
                  100.0 * FractionInRegion(g, d, Info(c).region), err);
    }
  }
}

TEST(FaceModelTest, DefaultFaceIsValid) { ExpectValidFace(DefaultFace(), "default", true); }

TEST(FaceModelTest, EachControlMovesMostlyItsOwnSide) {
  const FaceGeometry& g = DefaultFace().geometry();
  for (int c = 0; c < kNumMuscles; ++c) {
    if (Info(c).side == Side::kMidline) continue;
    const Field3 d = DefaultFace().MuscleDisplacementField(c);
    double own = 0, other = 0;
    for (size_t v = 0; v < d.size(); ++v) {
      if (g.labels[v].side == Info(c).side) own += d[v].norm();
      if (g.labels[v].side != Info(c).side && g.labels[v].side != Side::kMidline)
        other += d[v].norm();
    }
    EXPECT_GT(own, 9.0 * other) << Name(c);
  }
}

TEST(FaceModelTest, ZeroActivationIsExactlyTheRestShape) {
  FaceModel face;
  face.Settle(NeutralMotorVector());
  EXPECT_EQ(face.mesh().positions, face.rest_mesh().positions);
  face.Settle(*FindExpression("surprise"));
  EXPECT_GT(MaxNorm(Displacement(face)), 5.0);
  face.Settle(MotorVector::Zero());
  EXPECT_EQ(face.mesh().positions, face.rest_mesh().positions);
}

TEST(FaceModelTest, PoseControlsDoNotDeformTheFace) {
  FaceModel face;
  MotorVector y = NeutralMotorVector();
  y[kHeadTx] = 0.3f;
  y[kHeadYaw] = 0.5f;
  y[kHeadScale] = 1.5f;
  y[kHeadPitch] = -0.4f;
  face.Settle(y);
  EXPECT_EQ(face.mesh().positions, face.rest_mesh().positions);
}

TEST(FaceModelTest, FullSmileMovesMouthCorners8To15Mm) {
  FaceModel face;
  face.Settle(*FindExpression("smile"));
  const FaceGeometry& g = face.geometry();
  for (uint32_t corner : g.mouth_corner) {
    const Eigen::Vector3f d = face.mesh().positions[corner] - face.rest_mesh().positions[corner];
    std::printf("smile: mouth corner moves %.2f mm\n", d.norm());
    EXPECT_GE(d.norm(), kSmileMinMm);
    EXPECT_LE(d.norm(), kSmileMaxMm);
    EXPECT_GT(d.y(), 3.0f) << "a smile raises the corners";
    EXPECT_GT(std::abs(face.mesh().positions[corner].x()),
              std::abs(face.rest_mesh().positions[corner].x()))
        << "and draws them back toward the ears";
  }
}

TEST(FaceModelTest, ControlsMoveTheirFeatureTheRightWay) {
  const FaceModel& face = DefaultFace();
  const FaceGeometry& g = face.geometry();
  const uint32_t corner = g.mouth_corner[0];  // left
  auto at = [&](int c, uint32_t v) { return face.MuscleDisplacementField(c)[v]; };
  EXPECT_GT(at(kZygomaticMajorL, corner).y(), 3.f);
  EXPECT_LT(at(kDepressorAnguliOrisL, corner).y(), -3.f);
  EXPECT_GT(at(kRisoriusL, corner).x(), 3.f);
  EXPECT_LT(at(kOrbicularisOris, corner).x(), -3.f);
  EXPECT_LT(at(kJawOpen, g.lower_lip_mid).y(), -15.f);
  EXPECT_LT(at(kDepressorLabiiInferioris, g.lower_lip_mid).y(), -2.f);
  // Upper-lip elevators lift the upper lip (most under their insertion).
  for (int c : {kLevatorLabiiSuperiorisL, kLevatorLabiiAlaequeNasiL}) {
    const Field3 d = face.MuscleDisplacementField(c);
    float lift = 0;
    for (size_t v = 0; v < d.size(); ++v) {
      if (g.labels[v].area == FaceArea::kUpperLip && g.mesh.materials[v] == Material::kLip)
        lift = std::max(lift, d[v].y());
    }
    EXPECT_GT(lift, 3.f) << Name(c);
  }
  // Brow vertices: frontalis raises, corrugator lowers and draws medially.
  double raise = 0, lower = 0, medial = 0;
  int n = 0;
  for (size_t v = 0; v < g.mesh.vertex_count(); ++v) {
    if (g.mesh.materials[v] != Material::kBrow || g.labels[v].side != Side::kLeft) continue;
    raise += at(kFrontalisInnerL, v).y() + at(kFrontalisOuterL, v).y();
    const Eigen::Vector3f cd = at(kCorrugatorL, v);
    lower += cd.y();
    medial += cd.x();
    ++n;
  }
  ASSERT_GT(n, 10);
  EXPECT_GT(raise / n, 3.0);
  EXPECT_LT(lower / n, -0.5);
  EXPECT_LT(medial / n, -0.5);
}

TEST(FaceModelTest, BlinkClosesTheFissure) {
  FaceModel face;
  const FaceGeometry& g = face.geometry();
  auto fissure = [&](const FaceMesh& mesh) { return LeftFissureHeight(g, mesh); };
  const double open = fissure(face.rest_mesh());
  EXPECT_GT(open, 8.0);
  MotorVector y = NeutralMotorVector();
  y[kUpperEyelidL] = 1.f;
  face.Settle(y);
  EXPECT_NEAR(fissure(face.mesh()), 0.0, 0.3);
  y[kUpperEyelidL] = 0.f;
  y[kOrbicularisOculiL] = 1.f;
  face.Settle(y);
  const double squint = fissure(face.mesh());
  EXPECT_LT(squint, 0.7 * open);
  EXPECT_GT(squint, 1.0);
}

// Open, the upper lid folds back under the brow into a deep sulcus; shut,
// the skin from the lash line to the brow covers the eye. Without the
// sulcus fill the sulcus stayed a wall facing down, the darkest thing
// over a shut eye under a light from above, which dlib read as the upper
// edge of an open eye.
TEST(FaceModelTest, AShutUpperLidLeavesNoWallUnderTheBrow) {
  FaceModel face;
  const FaceGeometry& g = face.geometry();
  MotorVector y = NeutralMotorVector();
  y[kUpperEyelidL] = y[kUpperEyelidR] = 1.f;
  face.Settle(y);
  const FaceMesh& shut = face.mesh();
  int columns = 0;
  for (const UpperOrbitColumn& column : g.upper_orbit_columns[0]) {
    if (column.fill < 0.99f) continue;  // the middle of the socket
    ++columns;
    const std::vector<uint32_t>& v = column.vertices;
    size_t brow = 0;
    for (size_t i = 0; i < v.size(); ++i) {
      if (shut.positions[v[i]].z() > shut.positions[v[brow]].z()) brow = i;
    }
    float lowest = 1.f, fill = 0.f;
    for (size_t i = 0; i <= brow; ++i) {
      lowest = std::min(lowest, shut.normals[v[i]].y());
      fill = std::max(fill, g.sulcus_fill[v[i]]);
    }
    std::printf("column at x %.1f: steepest normal y %.2f, fill up to %.2f mm\n",
                shut.positions[v[0]].x(), lowest, fill);
    EXPECT_GT(lowest, kShutLidLowestNormalY) << "column at x " << shut.positions[v[0]].x();
  }
  EXPECT_GE(columns, 8);
}

TEST(FaceModelTest, OrbicularisOrisPursesWithoutPartingTheLips) {
  FaceModel face;
  const FaceGeometry& g = face.geometry();
  // The lips meet at the midline where upper_lip_mid and lower_lip_mid
  // rest; their vertical separation is how far the mouth opens there.
  auto opening = [&](const FaceMesh& mesh) {
    return mesh.positions[g.upper_lip_mid].y() - mesh.positions[g.lower_lip_mid].y();
  };
  const double rest = opening(face.rest_mesh());
  MotorVector y = NeutralMotorVector();
  for (float a : {0.45f, 0.9f}) {
    y[kOrbicularisOris] = a;
    face.Settle(y);
    const double forward = face.mesh().positions[g.upper_lip_mid].z() -
                           face.rest_mesh().positions[g.upper_lip_mid].z();
    std::printf("orbicularis oris %.2f: lips %.2f mm apart (rest %.2f), %.2f mm forward\n", a,
                opening(face.mesh()), rest, forward);
    // A pucker pushes the lips forward; it does not open the mouth.
    EXPECT_LE(opening(face.mesh()), rest + 0.5) << a;
    EXPECT_GT(forward, 2.0 * a) << a;
  }
}

TEST(FaceModelTest, LidsNeverEnterTheEyeballs) {
  FaceModel face;
  for (float b = 0.f; b <= 1.001f; b += 0.25f) {
    for (float s = 0.f; s <= 1.001f; s += 0.25f) {
      MotorVector y = NeutralMotorVector();
      y[kUpperEyelidL] = y[kUpperEyelidR] = b;
      y[kOrbicularisOculiL] = y[kOrbicularisOculiR] = s;
      y[kFrontalisInnerL] = y[kFrontalisOuterR] = 1.f - s;
      y[kCorrugatorL] = y[kCorrugatorR] = s;
      face.Settle(y);
      EXPECT_GE(MinEyeballLevel(face.geometry(), face.mesh()), 1.0)
          << "blink " << b << " squint " << s;
    }
  }
}

TEST(FaceModelTest, DisplacementFieldIsLinearInMuscleActivation) {
  FaceModel face;
  for (int c : {kZygomaticMajorL, kFrontalisInnerR, kOrbicularisOris, kMentalis}) {
    const Field3 unit = face.MuscleDisplacementField(c);
    MotorVector y = NeutralMotorVector();
    y[c] = 0.5f;
    face.Settle(y);
    const Field3 half = Displacement(face);
    double err = 0;
    for (size_t v = 0; v < unit.size(); ++v) {
      err = std::max<double>(err, (half[v] - 0.5f * unit[v]).norm());
    }
    EXPECT_LT(err, 1e-3 * MaxNorm(unit)) << Name(c);
  }
}

TEST(FaceModelTest, DisplacementFieldMatchesSettleAndLeavesStateAlone) {
  FaceModel face;
  face.Settle(*FindExpression("frown"));
  const auto before = face.mesh().positions;
  const Field3 field = face.MuscleDisplacementField(kJawOpen);
  EXPECT_EQ(face.mesh().positions, before);
  MotorVector y = NeutralMotorVector();
  y[kJawOpen] = 1.f;
  face.Settle(y);
  const Field3 settled = Displacement(face);
  double err = 0;
  for (size_t v = 0; v < field.size(); ++v) {
    err = std::max<double>(err, (field[v] - settled[v]).norm());
  }
  EXPECT_LT(err, 1e-4);
}

class ConformationTest : public ::testing::TestWithParam<Conformation> {};

TEST_P(ConformationTest, FaceStaysValid) {
  FaceModel face(GetParam());
  const FaceGeometry& g = face.geometry();
  ExpectValidFace(face, "conformation");
  face.Settle(NeutralMotorVector());
  EXPECT_EQ(face.mesh().positions, face.rest_mesh().positions);
  // The nose ends above the upper lip's edge (6.6 mm above the slit at
  // the midline): a long nose on a short mid-face must not run into it.
  EXPECT_GT(g.landmarks.subnasale_y, g.landmarks.mouth_y + kUpperLipMm);
  face.Settle(*FindExpression("smile"));
  for (uint32_t corner : g.mouth_corner) {
    const double d = (face.mesh().positions[corner] - face.rest_mesh().positions[corner]).norm();
    EXPECT_GE(d, kSmileMinMm);
    EXPECT_LE(d, kSmileMaxMm);
  }
  for (const char* e : {"blink_left", "wink", "angry"}) {
    face.Settle(*FindExpression(e));
    EXPECT_GE(MinEyeballLevel(g, face.mesh()), 1.0) << e;
  }
  // The shut eye stays shut and the closed mouth closed, whatever the eye's
  // size or the lips' thickness.
  const double open = LeftFissureHeight(g, face.rest_mesh());
  EXPECT_GT(open, 8.0 * GetParam().eye_size * 0.9);
  MotorVector y = NeutralMotorVector();
  y[kUpperEyelidL] = 1.f;
  face.Settle(y);
  EXPECT_NEAR(LeftFissureHeight(g, face.mesh()), 0.0, 0.3);
  y = NeutralMotorVector();
  y[kJawOpen] = 1.f;
  face.Settle(y);
  y[kJawOpen] = 0.f;
  face.Settle(y);
  EXPECT_NEAR(face.mesh().positions[g.upper_lip_mid].y(),
              face.mesh().positions[g.lower_lip_mid].y(), 1e-3);
}

INSTANTIATE_TEST_SUITE_P(
    Extremes, ConformationTest,
    ::testing::Values(
        Conformation{0.8f, 0.8f, 0.8f, 0.8f, 0.8f, 0.8f, 0.8f, 0.8f, 0.8f, 0.8f, 0.8f},
        Conformation{1.2f, 1.2f, 1.2f, 1.2f, 1.2f, 1.2f, 1.2f, 1.2f, 1.2f, 1.2f, 1.2f},
        Conformation{0.8f, 1.2f, 1.2f, 0.8f, 1.2f, 0.8f, 1.2f, 0.8f, 0.8f, 1.2f, 0.8f},
        Conformation{1.2f, 0.8f, 0.8f, 1.2f, 0.8f, 1.2f, 0.8f, 1.2f, 1.2f, 0.8f, 1.2f},
        // A long face with a short nose and a narrow jaw, and the converse:
        // the nose and the mouth stay apart (thick lips on the short one).
        Conformation{1.0f, 1.0f, 0.8f, 1.0f, 1.0f, 1.2f, 0.8f, 1.2f},
        Conformation{1.0f, 1.0f, 1.2f, 1.0f, 1.0f, 0.8f, 1.2f, 0.8f, 1.0f, 1.2f},
        // Large eyes close together under low brows, and the converse.
        Conformation{1.0f, 0.8f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.2f, 1.0f, 0.8f},
        Conformation{1.0f, 1.2f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 0.8f, 1.0f, 1.2f}));

}  // namespace
}  // namespace mimic
