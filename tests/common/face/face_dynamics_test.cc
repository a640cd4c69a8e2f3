// Time behaviour of the face: stability, settling, relaxation, and
// independence from how callers slice time.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "common/face/expressions.h"
#include "common/face/face_geometry.h"
#include "common/face/face_model.h"
#include "tests/common/face/face_test_util.h"

namespace mimic {
namespace {

using testing::AllFinite;
using testing::Displacement;
using testing::Field3;
using testing::MaxNorm;
using testing::MinEyeballLevel;

constexpr double kMaxOvershoot = 0.10;
constexpr double kSettleSeconds = 0.300;
constexpr double kSettleBand = 0.02;  // "settled" = within 2 % of the final displacement
constexpr double kBoundMm = 60.0;     // nothing ever moves further than this

MotorVector RandomFaceVector(std::mt19937& rng) {
  std::uniform_real_distribution<float> u(0.f, 1.f);
  MotorVector y = NeutralMotorVector();
  for (int c = 0; c < kNumMuscles; ++c) y[c] = u(rng) < 0.4f ? u(rng) : 0.f;
  return y;
}

TEST(FaceDynamicsTest, RandomAbruptlySwitchingInputStaysFiniteAndBounded) {
  FaceModel face;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> hold(1, 40);
  std::uniform_real_distribution<float> wild(-5.f, 5.f);
  int left = 0;
  double worst = 0;
  for (int step = 0; step < 10000; ++step) {
    if (left-- <= 0) {
      MotorVector y = RandomFaceVector(rng);
      // Now and then all-or-nothing and out-of-range input, clamped by the face.
      if (step % 7 == 0) {
        for (int c = 0; c < kNumMuscles; ++c) y[c] = wild(rng);
      }
      if (step % 11 == 0) y.setConstant(step % 2 ? 1.f : 0.f);
      face.SetActivations(y);
      left = hold(rng);
    }
    face.Step(face.time_step());
    if (step % 50 == 0) {
      ASSERT_TRUE(AllFinite(face.mesh())) << "step " << step;
      worst = std::max(worst, MaxNorm(Displacement(face)));
      ASSERT_LT(worst, kBoundMm) << "step " << step;
      ASSERT_GE(MinEyeballLevel(face.geometry(), face.mesh()), 1.0) << "step " << step;
    }
  }
  EXPECT_GT(worst, 10.0) << "the input should have moved the face";
}

TEST(FaceDynamicsTest, RelaxesExactlyToRestAfterActivity) {
  FaceModel face;
  std::mt19937 rng(3);
  for (int i = 0; i < 20; ++i) {
    face.SetActivations(RandomFaceVector(rng));
    face.Step(0.05);
  }
  EXPECT_GT(MaxNorm(Displacement(face)), 1.0);
  face.SetActivations(NeutralMotorVector());
  face.Step(1.0);
  EXPECT_LT(MaxNorm(Displacement(face)), 0.05);
  face.Step(3.0);
  EXPECT_EQ(face.mesh().positions, face.rest_mesh().positions);
}

// The response of one control to a step from rest to full activation:
// tracked on the vertex that moves most, projected on its final motion.
struct StepResponse {
  double overshoot = 0;    // max over time of (projection / final) - 1
  double settle_time = 0;  // last time the whole face was outside the band
  double final_mm = 0;
};

StepResponse MeasureStep(int control) {
  FaceModel face;
  const Field3 final_field = face.MuscleDisplacementField(control);
  size_t top = 0;
  for (size_t v = 0; v < final_field.size(); ++v) {
    if (final_field[v].norm() > final_field[top].norm()) top = v;
  }
  const Eigen::Vector3f final_top = final_field[top];
  const double final_max = MaxNorm(final_field);
  MotorVector y = NeutralMotorVector();
  y[control] = 1.f;
  face.SetActivations(y);
  StepResponse r;
  r.final_mm = final_max;
  const double dt = 1.0 / 180.0;
  for (double t = dt; t < 1.0; t += dt) {
    face.Step(dt);
    const Field3 d = Displacement(face);
    const double proj = d[top].dot(final_top) / final_top.squaredNorm();
    r.overshoot = std::max(r.overshoot, proj - 1.0);
    double err = 0;
    for (size_t v = 0; v < d.size(); ++v) {
      err = std::max<double>(err, (d[v] - final_field[v]).norm());
    }
    if (err > kSettleBand * final_max) r.settle_time = t;
  }
  return r;
}

TEST(FaceDynamicsTest, StepChangeSettlesWithoutRinging) {
  for (int c : {kZygomaticMajorL, kFrontalisInnerR, kJawOpen, kUpperEyelidL, kOrbicularisOris,
                kOrbicularisOculiR, kMentalis}) {
    const StepResponse r = MeasureStep(c);
    std::printf("step response %-24s final %5.2f mm  overshoot %5.2f %%  settled (2 %%) %5.1f ms\n",
                std::string(Info(c).name).c_str(), r.final_mm, 100.0 * r.overshoot,
                1000.0 * r.settle_time);
    EXPECT_LT(r.overshoot, kMaxOvershoot) << Info(c).name;
    EXPECT_LT(r.settle_time, kSettleSeconds) << Info(c).name;
    // It is dynamics, not an instant blend: the first frame is far from done.
    EXPECT_GT(r.settle_time, 0.05) << Info(c).name;
  }
}

TEST(FaceDynamicsTest, MotionSpreadsThroughTheTissueOverTime) {
  // Right after a step the skin near the insertion leads the skin further
  // away; both end at their settled displacement.
  FaceModel face;
  const FaceGeometry& g = face.geometry();
  const Field3 final_field = face.MuscleDisplacementField(kZygomaticMajorL);
  MotorVector y = NeutralMotorVector();
  y[kZygomaticMajorL] = 1.f;
  face.SetActivations(y);
  face.Step(0.02);
  const Field3 early = Displacement(face);
  const uint32_t corner = g.mouth_corner[0];
  const double near_ratio = early[corner].norm() / final_field[corner].norm();
  EXPECT_GT(near_ratio, 0.05);
  EXPECT_LT(near_ratio, 0.9);
}

TEST(FaceDynamicsTest, StateDoesNotDependOnHowTimeIsSliced) {
  FaceModel a, b;
  const MotorVector y = *FindExpression("surprise");
  a.SetActivations(y);
  b.SetActivations(y);
  for (int i = 0; i < 30; ++i) a.Step(1.0 / 60.0);
  for (int i = 0; i < 90; ++i) b.Step(1.0 / 180.0);
  EXPECT_EQ(a.mesh().positions, b.mesh().positions);
  EXPECT_NEAR(a.simulated_time(), 0.5, 1e-9);
  // Odd slices that do not fill a step carry over.
  FaceModel c;
  c.SetActivations(y);
  for (int i = 0; i < 50; ++i) c.Step(1.0 / 100.0);
  EXPECT_EQ(c.mesh().positions, a.mesh().positions);
}

TEST(FaceDynamicsTest, LongStepReachesTheSettledShape) {
  FaceModel stepped, settled;
  const MotorVector y = *FindExpression("smile");
  stepped.SetActivations(y);
  stepped.Step(2.0);
  settled.Settle(y);
  double err = 0;
  for (size_t v = 0; v < stepped.mesh().vertex_count(); ++v) {
    err = std::max<double>(err, (stepped.mesh().positions[v] - settled.mesh().positions[v]).norm());
  }
  EXPECT_LT(err, 0.01);
}

TEST(FaceDynamicsTest, IgnoresNonsenseTime) {
  FaceModel face;
  face.SetActivations(*FindExpression("smile"));
  face.Step(-1.0);
  face.Step(std::nan(""));
  face.Step(0.0);
  EXPECT_EQ(face.mesh().positions, face.rest_mesh().positions);
  EXPECT_EQ(face.simulated_time(), 0.0);
}

}  // namespace
}  // namespace mimic
