#include "sender/calib/examples.h"

#include <gtest/gtest.h>

namespace mimic {
namespace {

constexpr int kEye = static_cast<int>(FaceRegion::kLeftEye);
constexpr int kMouthR = static_cast<int>(FaceRegion::kMouth);

LabelledScores Frame(int target, float open, float closed, float mouth) {
  LabelledScores s;
  s.target = target;
  s.x[kEye] = Eigen::VectorXf(2);
  s.x[kEye] << open, closed;
  s.x[kMouthR] = Eigen::VectorXf(1);
  s.x[kMouthR] << mouth;
  return s;
}

TEST(PairByTargetTest, AveragesEachTargetsFramesPerRegion) {
  MotorVector closed = NeutralMotorVector();
  closed[kUpperEyelidL] = 1;
  std::vector<CalibrationTarget> targets = {{"open", NeutralMotorVector()}, {"closed", closed}};
  std::vector<LabelledScores> frames = {Frame(0, 0.9f, 0.3f, 1), Frame(0, 1.0f, 0.5f, 1),
                                        Frame(-1, 0.0f, 0.0f, 0), Frame(1, 0.4f, 1.0f, 1)};
  auto sets = PairByTarget(targets, frames, Coupling::kDecoupled);
  ASSERT_TRUE(sets.ok()) << sets.status().ToString();
  ASSERT_EQ(sets->size(), 2u);  // left eye and mouth
  const ExampleSet& eye = (*sets)[0];
  EXPECT_EQ(eye.region, FaceRegion::kLeftEye);
  ASSERT_EQ(eye.x.rows(), 2);
  EXPECT_NEAR(eye.x(0, 0), 0.95f, 1e-6f);
  EXPECT_NEAR(eye.x(0, 1), 0.4f, 1e-6f);
  EXPECT_EQ(eye.y(1, 1), 1.0f);  // upper_eyelid_l is the eye's 2nd output
  EXPECT_EQ(eye.labels[1], "closed");
}

TEST(PairByTargetTest, SkipsFramesScoredBeforeTheLastViewExisted) {
  std::vector<CalibrationTarget> targets = {{"a", NeutralMotorVector()}};
  LabelledScores early = Frame(0, 1, 0, 1);
  early.x[kEye] = Eigen::VectorXf::Ones(1);
  auto sets = PairByTarget(targets, {early, Frame(0, 0.5f, 0.5f, 1)}, Coupling::kDecoupled);
  ASSERT_TRUE(sets.ok());
  EXPECT_NEAR((*sets)[0].x(0, 0), 0.5f, 1e-6f);
}

TEST(PairByTargetTest, BadLabelsAndEmptyInputAreRefused) {
  std::vector<CalibrationTarget> targets = {{"a", NeutralMotorVector()}};
  EXPECT_FALSE(PairByTarget(targets, {Frame(3, 1, 0, 1)}, Coupling::kDecoupled).ok());
  EXPECT_FALSE(PairByTarget({}, {}, Coupling::kDecoupled).ok());
  EXPECT_FALSE(PairByTarget(targets, {Frame(-1, 1, 0, 1)}, Coupling::kDecoupled).ok());
}

TEST(FitMapperTest, FittedMapperReproducesTheTargets) {
  MotorVector closed = NeutralMotorVector();
  closed[kUpperEyelidL] = 1;
  closed[kJawOpen] = 0.7f;
  std::vector<CalibrationTarget> targets = {{"open", NeutralMotorVector()}, {"closed", closed}};
  std::vector<LabelledScores> frames = {Frame(0, 1.0f, 0.4f, 1.0f), Frame(1, 0.4f, 1.0f, 0.2f)};
  auto sets = PairByTarget(targets, frames, Coupling::kDecoupled);
  ASSERT_TRUE(sets.ok());
  auto mapper = FitMapper(*sets, Coupling::kDecoupled);
  ASSERT_TRUE(mapper.ok()) << mapper.status().ToString();
  MotorVector y;
  ASSERT_TRUE(mapper->MapScores(frames[1].x, &y).ok());
  EXPECT_NEAR(y[kUpperEyelidL], 1.0f, 1e-5f);
  EXPECT_NEAR(y[kJawOpen], 0.7f, 1e-5f);
  ASSERT_TRUE(mapper->MapScores(frames[0].x, &y).ok());
  EXPECT_NEAR(y[kUpperEyelidL], 0.0f, 1e-5f);
}

}  // namespace
}  // namespace mimic

namespace mimic {
namespace {

TEST(PairByTargetTest, MeasuresTheScoreNoiseOfEachRegion) {
  std::vector<CalibrationTarget> targets = {{"a", NeutralMotorVector()}};
  // Left-eye scores alternate ±0.1 around their mean in one coordinate.
  auto sets = PairByTarget(targets, {Frame(0, 0.9f, 0.5f, 1), Frame(0, 1.1f, 0.5f, 1)},
                           Coupling::kDecoupled);
  ASSERT_TRUE(sets.ok());
  EXPECT_NEAR((*sets)[0].noise_rms, 0.1, 1e-6);
  EXPECT_NEAR((*sets)[1].noise_rms, 0.0, 1e-6);  // mouth held still
}

}  // namespace
}  // namespace mimic
