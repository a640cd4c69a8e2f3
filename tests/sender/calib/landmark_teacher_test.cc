// The landmark teacher on landmarks made from the face model itself, where
// the answer is known: the pose and activations that made them, and a
// person whose face differs from the model's.
#include "sender/calib/landmark_teacher.h"

#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "common/face/face_model.h"
#include "sender/calib/teacher_blend.h"
#include "sender/calib/user_driven.h"

namespace mimic {
namespace {

constexpr double kActivationTolerance = 0.08;
constexpr double kAngleTolerance = 0.03;  // rad

const LandmarkBasis& Basis() {
  static const LandmarkBasis basis = [] {
    const FaceModel model;
    return MakeLandmarkBasis(MuscleFieldsFromModel(model));
  }();
  return basis;
}

// The 68 points of the model at activations `y`, posed as the teacher's
// header says, with an extra per-landmark shape `shape` (head frame, mm).
Landmarks Render(const MotorVector& y, double s, double roll, double yaw, double pitch,
                 const Eigen::Vector2d& t,
                 const Eigen::Matrix<double, 3, kNumModelLandmarks>& shape) {
  const LandmarkBasis& b = Basis();
  Eigen::Matrix<double, 3, kNumModelLandmarks> p = b.rest + shape;
  for (int j = 0; j < kNumMuscles; ++j) p += double(y[j]) * b.field[j];
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(-roll, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  Landmarks l;
  for (int k = 0; k < kNumModelLandmarks; ++k) {
    const Eigen::Vector3d q = r * p.col(k);
    l.p[k] = Eigen::Vector2f(static_cast<float>(s * q.x() + t.x()),
                             static_cast<float>(-s * q.y() + t.y()));
  }
  return l;
}

const Eigen::Matrix<double, 3, kNumModelLandmarks> kNoShape =
    Eigen::Matrix<double, 3, kNumModelLandmarks>::Zero();

TEST(LandmarkTeacherTest, RecoversThePoseAndActivationsOfTheModelsOwnLandmarks) {
  LandmarkTeacher teacher(Basis());
  MotorVector y = NeutralMotorVector();
  y[kJawOpen] = 0.5f;
  y[kZygomaticMajorL] = 0.6f;
  y[kZygomaticMajorR] = 0.6f;
  y[kUpperEyelidL] = 0.8f;
  y[kFrontalisInnerR] = 0.7f;
  const TeacherFit fit =
      teacher.Fit(Render(y, 2.5, 0.10, 0.20, -0.10, Eigen::Vector2d(200, 150), kNoShape));
  EXPECT_TRUE(fit.trusted);
  EXPECT_LT(fit.rms_px, 1.5);  // px at 2.5 px/mm
  EXPECT_NEAR(fit.y[kJawOpen], 0.5, kActivationTolerance);
  EXPECT_NEAR(fit.y[kZygomaticMajorL], 0.6, kActivationTolerance);
  EXPECT_NEAR(fit.y[kZygomaticMajorR], 0.6, kActivationTolerance);
  EXPECT_NEAR(fit.y[kUpperEyelidL], 0.8, kActivationTolerance);
  EXPECT_NEAR(fit.y[kUpperEyelidR], 0.0, kActivationTolerance);  // a wink stays a wink
  EXPECT_NEAR(fit.y[kFrontalisInnerR], 0.7, 2 * kActivationTolerance);
  EXPECT_NEAR(fit.y[kHeadRoll], 0.10, kAngleTolerance);
  EXPECT_NEAR(fit.y[kHeadYaw], 0.20, kAngleTolerance);
  EXPECT_NEAR(fit.y[kHeadPitch], -0.10, kAngleTolerance);
  EXPECT_NEAR(fit.scale_px_per_mm, 2.5, 0.05);
}

TEST(LandmarkTeacherTest, APersonsOwnFaceShapeIsNotReadAsAnExpression) {
  // A wider mouth, narrower eyes and higher brows than the model's, always.
  Eigen::Matrix<double, 3, kNumModelLandmarks> shape = kNoShape;
  for (int k : {48, 60}) shape(0, k) = -3.0;
  for (int k : {54, 64}) shape(0, k) = 3.0;
  for (int k : {37, 38, 43, 44}) shape(1, k) = -1.5;
  for (int k = 17; k <= 26; ++k) shape(1, k) = 2.0;
  // Expressions some of the time; neutral in a third of the frames.
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<std::optional<Landmarks>> frames;
  std::vector<MotorVector> truth;
  for (int f = 0; f < 90; ++f) {
    MotorVector y = NeutralMotorVector();
    if (f % 3 != 0) {
      y[kJawOpen] = 0.6f * u(rng);
      y[kZygomaticMajorL] = y[kZygomaticMajorR] = 0.7f * u(rng);
      y[kUpperEyelidL] = y[kUpperEyelidR] = u(rng) < 0.2f ? 0.9f : 0.0f;
    }
    truth.push_back(y);
    frames.push_back(Render(y, 3.0, 0.05 * u(rng), 0.0, 0.0, Eigen::Vector2d(180, 140), shape));
  }
  LandmarkTeacher naive(Basis());
  LandmarkTeacher taught(Basis());
  const std::vector<TeacherFit> fits = taught.FitIdentity(frames);
  double naive_err = 0, taught_err = 0;
  for (size_t f = 0; f < frames.size(); ++f) {
    ASSERT_TRUE(fits[f].trusted) << "frame " << f;
    const TeacherFit raw = naive.Fit(*frames[f]);
    for (int j : {kZygomaticMajorL, kZygomaticMajorR, kFrontalisInnerL, kFrontalisOuterL}) {
      naive_err += std::abs(raw.y[j] - truth[f][j]);
      taught_err += std::abs(fits[f].y[j] - truth[f][j]);
    }
  }
  naive_err /= frames.size() * 4;
  taught_err /= frames.size() * 4;
  EXPECT_LT(taught_err, 0.06);
  EXPECT_LT(taught_err, 0.5 * naive_err);
  // The neutral frames read as neutral.
  for (size_t f = 0; f < frames.size(); f += 3) {
    EXPECT_LT(fits[f].y[kZygomaticMajorL], 0.1) << "frame " << f;
    EXPECT_LT(fits[f].y[kJawOpen], 0.1) << "frame " << f;
  }
}

TEST(LandmarkTeacherTest, ANarrowMouthThatSmilesOftenRestsUnpursed) {
  // The mouth's neutral width, narrower than the model's, is the one
  // orbicularis oris makes; the person smiles in two frames of three, and
  // a smile stretches the lips out of that narrowness (as franck.mp4's
  // do), so in most frames the narrow mouth is not there to see.
  Eigen::Matrix<double, 3, kNumModelLandmarks> shape = kNoShape;
  shape.topRows<2>() = 0.4 * Basis().field[kOrbicularisOris].topRows<2>();
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<std::optional<Landmarks>> frames;
  std::vector<bool> neutral;
  for (int f = 0; f < 90; ++f) {
    MotorVector y = NeutralMotorVector();
    neutral.push_back(f % 3 == 0);
    if (!neutral.back()) y[kZygomaticMajorL] = y[kZygomaticMajorR] = 0.4f + 0.4f * u(rng);
    frames.push_back(Render(y, 3.0, 0.03 * u(rng), 0.0, 0.0, Eigen::Vector2d(180, 140),
                            neutral.back() ? shape : kNoShape));
  }
  LandmarkTeacher taught(Basis());
  const std::vector<TeacherFit> fits = taught.FitIdentity(frames);
  double pursed = 0, smile = 0;
  int n = 0, s = 0;
  for (size_t f = 0; f < frames.size(); ++f) {
    ASSERT_TRUE(fits[f].trusted) << "frame " << f;
    if (neutral[f]) {
      pursed += fits[f].y[kOrbicularisOris];
      ++n;
    } else {
      smile += 0.5 * (fits[f].y[kZygomaticMajorL] + fits[f].y[kZygomaticMajorR]);
      ++s;
    }
  }
  std::printf("neutral frames: orbicularis oris %.3f; smiling frames: zygomatic %.3f\n",
              pursed / n, smile / s);
  EXPECT_LT(pursed / n, 0.1) << "the person's neutral mouth read as pursed";
  EXPECT_GT(smile / s, 0.3) << "and their smiles still read as smiles";
}

TEST(LandmarkTeacherTest, BothEyesClosingIsABlinkOfBothLids) {
  LandmarkTeacher teacher(Basis());
  MotorVector y = NeutralMotorVector();
  y[kUpperEyelidL] = y[kUpperEyelidR] = 1.0f;
  const TeacherFit fit =
      teacher.Fit(Render(y, 2.0, 0.0, 0.0, 0.0, Eigen::Vector2d(160, 120), kNoShape));
  EXPECT_GT(fit.y[kUpperEyelidL], 0.85);
  EXPECT_GT(fit.y[kUpperEyelidR], 0.85);
  EXPECT_NEAR(fit.y[kUpperEyelidL], fit.y[kUpperEyelidR], 0.05);
}

TEST(TeacherBlendTest, FollowsAGoodFitAndIgnoresABadOne) {
  MotorVector views = NeutralMotorVector();
  views[kJawOpen] = 0.2f;
  views[kHeadTx] = 0.1f;
  TeacherFit fit;
  fit.y = NeutralMotorVector();
  fit.y[kJawOpen] = 0.8f;
  fit.y[kHeadYaw] = 0.3f;
  fit.y[kHeadTx] = -0.4f;  // the tracker's, never the teacher's
  fit.iod_px = 100;
  fit.rms_px = 1;  // well inside the trusted residual (8 px)
  MotorVector y = BlendWithTeacher(views, fit, 1.0, 0.08);
  EXPECT_FLOAT_EQ(y[kJawOpen], 0.8f);
  EXPECT_FLOAT_EQ(y[kHeadYaw], 0.3f);
  EXPECT_FLOAT_EQ(y[kHeadTx], 0.1f);
  y = BlendWithTeacher(views, fit, 0.5, 0.08);
  EXPECT_FLOAT_EQ(y[kJawOpen], 0.5f);
  fit.rms_px = 9;  // past the trusted residual: the views alone
  y = BlendWithTeacher(views, fit, 1.0, 0.08);
  EXPECT_FLOAT_EQ(y[kJawOpen], 0.2f);
}

}  // namespace
}  // namespace mimic
