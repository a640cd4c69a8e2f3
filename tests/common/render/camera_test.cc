// The camera math the renderer and its tests share: the face centre lands
// in the image centre, and each pose control moves the head the way
// motor_set.h documents.
#include "common/render/camera.h"

#include <gtest/gtest.h>

namespace mimic {
namespace {

constexpr float kPixelTolerance = 0.05f;

const CameraOptions kCamera;

Eigen::Vector2f Project(const MotorVector& y, const Eigen::Vector3f& p, int w = 640, int h = 480) {
  return ProjectToPixel(MakeViewTransform(kCamera, y, w, h), p);
}

TEST(CameraTest, FaceCentreProjectsToImageCentreAtRest) {
  const Eigen::Vector2f c = Project(NeutralMotorVector(), kCamera.face_centre_mm);
  EXPECT_NEAR(c.x(), 320, kPixelTolerance);
  EXPECT_NEAR(c.y(), 240, kPixelTolerance);
}

TEST(CameraTest, SubjectsLeftAndUpAreViewersRightAndImageUp) {
  const Eigen::Vector3f left = kCamera.face_centre_mm + Eigen::Vector3f(30, 0, 0);
  const Eigen::Vector3f up = kCamera.face_centre_mm + Eigen::Vector3f(0, 30, 0);
  EXPECT_GT(Project(NeutralMotorVector(), left).x(), 320);
  EXPECT_LT(Project(NeutralMotorVector(), up).y(), 240);
}

TEST(CameraTest, TranslationIsAFractionOfTheImage) {
  MotorVector y = NeutralMotorVector();
  y[kHeadTx] = 0.1f;
  y[kHeadTy] = 0.25f;
  const Eigen::Vector2f c = Project(y, kCamera.face_centre_mm);
  EXPECT_NEAR(c.x(), 320 + 64, kPixelTolerance);
  EXPECT_NEAR(c.y(), 240 + 120, kPixelTolerance);
}

TEST(CameraTest, ScaleGrowsTheFaceAboutItsCentre) {
  MotorVector y = NeutralMotorVector();
  const Eigen::Vector3f p = kCamera.face_centre_mm + Eigen::Vector3f(20, 10, 0);
  const Eigen::Vector2f at_rest = Project(y, p) - Eigen::Vector2f(320, 240);
  y[kHeadScale] = 1.5f;
  const Eigen::Vector2f scaled = Project(y, p) - Eigen::Vector2f(320, 240);
  // The point stays at the face centre's depth, so the image scales exactly.
  EXPECT_NEAR(scaled.x(), 1.5f * at_rest.x(), kPixelTolerance);
  EXPECT_NEAR(scaled.y(), 1.5f * at_rest.y(), kPixelTolerance);
}

TEST(CameraTest, PositiveRollTurnsClockwiseInTheImage) {
  MotorVector y = NeutralMotorVector();
  y[kHeadRoll] = 0.3f;
  // Clockwise on screen: a point straight above the pivot moves right.
  const Eigen::Vector3f above = kCamera.rotation_centre_mm + Eigen::Vector3f(0, 60, 0);
  EXPECT_GT(Project(y, above).x(), Project(NeutralMotorVector(), above).x() + 5);
}

TEST(CameraTest, PositiveYawTurnsTheNoseToTheViewersRightAndPitchTipsItDown) {
  const Eigen::Vector3f nose = kCamera.face_centre_mm + Eigen::Vector3f(0, 0, 30);
  MotorVector y = NeutralMotorVector();
  y[kHeadYaw] = 0.3f;
  EXPECT_GT(Project(y, nose).x(), 320 + 10);
  y = NeutralMotorVector();
  y[kHeadPitch] = 0.3f;
  EXPECT_GT(Project(y, nose).y(), 240 + 10);
}

TEST(CameraTest, OutOfRangePoseIsClamped) {
  MotorVector wild = NeutralMotorVector();
  wild[kHeadTx] = 50.0f;
  MotorVector edge = NeutralMotorVector();
  edge[kHeadTx] = Info(kHeadTx).max;
  EXPECT_NEAR(Project(wild, kCamera.face_centre_mm).x(), Project(edge, kCamera.face_centre_mm).x(),
              kPixelTolerance);
}

TEST(CameraTest, PointsBehindTheCameraAreNotAPixel) {
  const Eigen::Vector3f behind = kCamera.face_centre_mm + Eigen::Vector3f(0, 0, 2 * kCamera.distance_mm);
  EXPECT_TRUE(Project(NeutralMotorVector(), behind).hasNaN());
}

}  // namespace
}  // namespace mimic
