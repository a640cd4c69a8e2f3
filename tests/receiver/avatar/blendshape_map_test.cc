#include "receiver/avatar/blendshape_map.h"

#include <gtest/gtest.h>

#include <limits>
#include <string_view>

namespace mimic {
namespace {

constexpr float kTolerance = 1e-4f;

const FaceModel& Face() {
  static const FaceModel face;
  return face;
}
const BlendshapeMap& Arkit() {
  static const BlendshapeMap m = FitBlendshapeMap(Face(), BlendshapeNames::kArkit);
  return m;
}
int Shape(const BlendshapeMap& m, std::string_view name) {
  for (int k = 0; k < m.size(); ++k) {
    if (m.names()[k] == name) return k;
  }
  ADD_FAILURE() << name;
  return 0;
}
std::vector<float> Weights(const BlendshapeMap& m, int control, float activation = 1.f) {
  MotorVector y = NeutralMotorVector();
  y[control] = activation;
  std::vector<float> w;
  m.Evaluate(y, &w);
  return w;
}

TEST(BlendshapeMapTest, HasTheFiftyTwoArkitNames) {
  ASSERT_EQ(Arkit().size(), 52);
  EXPECT_EQ(Arkit().names().front(), "eyeBlinkLeft");
  EXPECT_EQ(Arkit().names().back(), "tongueOut");
}

TEST(BlendshapeMapTest, RestIsNoShapeAtAll) {
  std::vector<float> w;
  Arkit().Evaluate(NeutralMotorVector(), &w);
  for (float v : w) EXPECT_EQ(v, 0.f);
}

TEST(BlendshapeMapTest, JawAndLidsAreTheirShapes) {
  EXPECT_GT(Weights(Arkit(), kJawOpen)[Shape(Arkit(), "jawOpen")], 0.85f);
  const auto blink = Weights(Arkit(), kUpperEyelidL);
  EXPECT_GT(blink[Shape(Arkit(), "eyeBlinkLeft")], 0.8f);
  EXPECT_EQ(blink[Shape(Arkit(), "eyeBlinkRight")], 0.f);
  EXPECT_EQ(blink[Shape(Arkit(), "jawOpen")], 0.f);
}

TEST(BlendshapeMapTest, SmileIsTheLargestShapeOfZygomaticOnItsOwnSide) {
  const auto w = Weights(Arkit(), kZygomaticMajorL);
  const int smile = Shape(Arkit(), "mouthSmileLeft");
  for (int k = 0; k < Arkit().size(); ++k) EXPECT_LE(w[k], w[smile]) << Arkit().names()[k];
  EXPECT_EQ(w[Shape(Arkit(), "mouthSmileRight")], 0.f);
}

TEST(BlendshapeMapTest, MirroredControlsGiveMirroredShapes) {
  const BlendshapeMap& m = Arkit();
  for (int c = 0; c < kNumMuscles; ++c) {
    const int mc = Info(c).mirror;
    for (int k = 0; k < m.size(); ++k) {
      std::string name = m.names()[k];
      for (auto [a, b] : {std::pair<std::string, std::string>{"Left", "Right"}, {"Right", "Left"}}) {
        const size_t at = name.rfind(a);
        if (at != std::string::npos && at + a.size() == name.size()) {
          name = name.substr(0, at) + b;
          break;
        }
      }
      EXPECT_NEAR(m.weights()(k, c), m.weights()(Shape(m, name), mc), 2e-3f)
          << Info(c).name << " " << m.names()[k];
    }
  }
}

TEST(BlendshapeMapTest, WeightsStayInTheUnitRangeWhateverTheInput) {
  MotorVector y = NeutralMotorVector();
  y.head<kNumMuscles>().setConstant(5.f);
  y[kJawOpen] = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> w;
  Arkit().Evaluate(y, &w);
  for (float v : w) {
    EXPECT_GE(v, 0.f);
    EXPECT_LE(v, 1.f);
  }
  // NaN counts as rest.
  y[kJawOpen] = 0.f;
  std::vector<float> rest;
  Arkit().Evaluate(y, &rest);
  EXPECT_EQ(w[Shape(Arkit(), "jawOpen")], rest[Shape(Arkit(), "jawOpen")]);
}

TEST(BlendshapeMapTest, GazeAndTongueAreBeyondMimic) {
  for (std::string_view s : {"eyeLookUpLeft", "eyeLookInRight", "tongueOut", "jawLeft"}) {
    EXPECT_LT(Arkit().reach()[Shape(Arkit(), s)].explained, 0.1f) << s;
  }
  EXPECT_GT(Arkit().reach()[Shape(Arkit(), "jawOpen")].explained, 0.95f);
  EXPECT_GT(Arkit().reach()[Shape(Arkit(), "eyeBlinkLeft")].explained, 0.95f);
}

TEST(BlendshapeMapTest, ResidualsAreSmallerThanTheFieldsTheyExplain) {
  for (int c = 0; c < kNumMuscles; ++c) {
    const ControlResidual& r = Arkit().residuals()[c];
    EXPECT_GT(r.explained, 0.f) << Info(c).name;
    EXPECT_LT(r.mean_mm, r.field_max_mm) << Info(c).name;
  }
}

TEST(BlendshapeMapTest, VrmVowelAndBlinksFollowJawAndLids) {
  const BlendshapeMap vrm = FitBlendshapeMap(Face(), BlendshapeNames::kVrm);
  ASSERT_EQ(vrm.size(), 11);
  EXPECT_GT(Weights(vrm, kJawOpen)[Shape(vrm, "A")], 0.8f);
  EXPECT_GT(Weights(vrm, kUpperEyelidR)[Shape(vrm, "Blink_R")], 0.8f);
  EXPECT_EQ(Weights(vrm, kUpperEyelidR)[Shape(vrm, "Blink_L")], 0.f);
}

TEST(BoxLeastSquaresTest, MatchesTheUnconstrainedSolutionInsideTheBox) {
  Eigen::MatrixXd g(2, 2);
  g << 2, 0.5, 0.5, 1;
  const Eigen::Vector2d want(0.3, 0.6);
  const Eigen::VectorXd w = BoxLeastSquares(g, g * want, Eigen::VectorXd::Zero(2));
  EXPECT_NEAR(w[0], 0.3, kTolerance);
  EXPECT_NEAR(w[1], 0.6, kTolerance);
  // Outside it: clamped to the box's faces.
  const Eigen::VectorXd c = BoxLeastSquares(g, g * Eigen::Vector2d(2.0, -1.0), Eigen::VectorXd::Zero(2));
  EXPECT_GE(c.minCoeff(), 0.0);
  EXPECT_LE(c.maxCoeff(), 1.0);
}

}  // namespace
}  // namespace mimic
