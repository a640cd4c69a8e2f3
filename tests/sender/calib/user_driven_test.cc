// The flow-fitting half of user-driven calibration on images with a known
// answer: a textured "face" is deformed by a known mix of two smooth
// displacement fields; dense flow + bounded least squares must recover the
// mix.
#include "sender/calib/user_driven.h"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace mimic {
namespace {

constexpr int kSize = 120;
constexpr float kActivationTolerance = 0.08f;

// Field of "muscle" j at canonical pixel (x, y), px per unit activation.
Eigen::Vector2f Field(int j, float x, float y) {
  const auto bump = [](float x, float y, float cx, float cy, float r) {
    return std::exp(-((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (r * r));
  };
  if (j == kJawOpen) return Eigen::Vector2f(0, 5.0f * bump(x, y, 60, 85, 22));        // down
  if (j == kZygomaticMajorL) return Eigen::Vector2f(4.0f * bump(x, y, 80, 70, 18), -2.0f * bump(x, y, 80, 70, 18));
  return Eigen::Vector2f::Zero();
}

cv::Mat Texture() {
  cv::Mat img(kSize, kSize, CV_32F);
  std::mt19937 rng(3);
  cv::Mat noise(kSize / 4, kSize / 4, CV_32F);
  cv::randu(noise, 40, 210);
  cv::resize(noise, img, img.size(), 0, 0, cv::INTER_CUBIC);
  cv::GaussianBlur(img, img, cv::Size(5, 5), 1.2);
  return img;
}

// view(p) = neutral(p − d(p)), d = Σ a_j field_j: each neutral point moves by d.
cv::Mat Deform(const cv::Mat& neutral, float jaw, float smile) {
  cv::Mat mx(kSize, kSize, CV_32F), my(kSize, kSize, CV_32F);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const Eigen::Vector2f d = jaw * Field(kJawOpen, x, y) + smile * Field(kZygomaticMajorL, x, y);
      mx.at<float>(y, x) = x - d.x();
      my.at<float>(y, x) = y - d.y();
    }
  cv::Mat out;
  cv::remap(neutral, out, mx, my, cv::INTER_CUBIC, cv::BORDER_REFLECT);
  return out;
}

MuscleFields GridFields() {
  MuscleFields f;
  for (int y = 4; y < kSize - 4; y += 3)
    for (int x = 4; x < kSize - 4; x += 3) {
      // px_per_mm = 1 and model origin = image origin: mm (x, −y).
      f.rest.positions.emplace_back(static_cast<float>(x), -static_cast<float>(y), 0.0f);
      f.rest.normals.emplace_back(0.0f, 0.0f, 1.0f);
      f.rest.materials.push_back(Material::kSkin);
    }
  for (int j : {kJawOpen, kZygomaticMajorL}) {
    for (const auto& p : f.rest.positions) {
      const Eigen::Vector2f d = Field(j, p.x(), -p.y());
      f.displacement[j].emplace_back(d.x(), -d.y(), 0.0f);
    }
  }
  return f;
}

TEST(UserDrivenTest, FlowFitRecoversTheMixOfDisplacementFields) {
  const cv::Mat tex = Texture();
  cv::Mat neutral8, view8;
  tex.convertTo(neutral8, CV_8U);
  Deform(tex, 0.6f, 0.3f).convertTo(view8, CV_8U);
  const MuscleBasis basis = ProjectMuscleFields(GridFields(), ModelProjection{});
  const cv::Mat flow = DenseFlow(neutral8, view8);
  auto a = FitActivations(basis, flow, cv::Rect2f(10, 30, 100, 85),
                          {kJawOpen, kZygomaticMajorL, kDepressorAnguliOrisL});
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  std::printf("recovered jaw %.3f (true 0.6), smile %.3f (true 0.3), unused %.3f\n", (*a)(0),
              (*a)(1), (*a)(2));
  EXPECT_NEAR((*a)(0), 0.6f, kActivationTolerance);
  EXPECT_NEAR((*a)(1), 0.3f, kActivationTolerance);
  EXPECT_NEAR((*a)(2), 0.0f, 1e-6f);  // no field: stays at its bound
}

TEST(UserDrivenTest, NoMotionFitsNeutral) {
  const cv::Mat tex = Texture();
  cv::Mat neutral8;
  tex.convertTo(neutral8, CV_8U);
  const MuscleBasis basis = ProjectMuscleFields(GridFields(), ModelProjection{});
  auto a = FitActivations(basis, DenseFlow(neutral8, neutral8), cv::Rect2f(0, 0, kSize, kSize),
                          {kJawOpen, kZygomaticMajorL});
  ASSERT_TRUE(a.ok());
  EXPECT_LT(a->cwiseAbs().maxCoeff(), 0.02f);
}

TEST(UserDrivenTest, ConsistencyCheckKeepsAgreeingFlowAndDropsTheRest) {
  // Forward (2, 1) everywhere; backward undoes it on the left half and
  // not on the right (as where a part is covered or shading changes).
  cv::Mat forward(20, 40, CV_32FC2, cv::Scalar(2.0f, 1.0f));
  cv::Mat backward(20, 40, CV_32FC2, cv::Scalar(-2.0f, -1.0f));
  backward(cv::Rect(20, 0, 20, 20)).setTo(cv::Scalar(2.0f, 1.0f));
  const cv::Mat checked = ConsistentFlow(forward, backward);
  int kept_left = 0, dropped_right = 0, dropped_edge = 0;
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 40; ++x) {
      const cv::Vec2f v = checked.at<cv::Vec2f>(y, x);
      const bool kept = std::isfinite(v[0]) && std::isfinite(v[1]);
      if (kept) {
        EXPECT_EQ(v, cv::Vec2f(2.0f, 1.0f));
      }
      if (y >= 19 || x >= 38) {
        dropped_edge += !kept;  // the target leaves the image
      } else if (x + 2 < 20) {
        kept_left += kept;
      } else if (x >= 20) {
        dropped_right += !kept;
      }
    }
  }
  EXPECT_EQ(kept_left, 18 * 19);
  EXPECT_EQ(dropped_right, 18 * 19);
  EXPECT_EQ(dropped_edge, 40 + 2 * 19);
}

TEST(UserDrivenTest, FitLeavesOutDroppedFlow) {
  // A flow that is garbage on half the points and NaN-marked there fits as
  // well as the clean flow alone.
  const MuscleBasis basis = ProjectMuscleFields(GridFields(), ModelProjection{});
  cv::Mat flow(kSize, kSize, CV_32FC2);
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      const Eigen::Vector2f f = 0.6f * Field(kJawOpen, x, y) + 0.3f * Field(kZygomaticMajorL, x, y);
      flow.at<cv::Vec2f>(y, x) = cv::Vec2f(f.x(), f.y());
    }
  }
  cv::Mat garbage = flow.clone();
  garbage(cv::Rect(0, 0, kSize / 2, kSize)).setTo(cv::Scalar(0.0f, -6.0f));
  cv::Mat marked = garbage.clone();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  marked(cv::Rect(0, 0, kSize / 2, kSize)).setTo(cv::Scalar(nan, nan));
  const cv::Rect2f all(0, 0, kSize, kSize);
  auto clean = FitActivations(basis, flow, all, {kJawOpen, kZygomaticMajorL});
  auto misread = FitActivations(basis, garbage, all, {kJawOpen, kZygomaticMajorL});
  auto dropped = FitActivations(basis, marked, all, {kJawOpen, kZygomaticMajorL});
  ASSERT_TRUE(clean.ok() && misread.ok() && dropped.ok());
  EXPECT_NEAR((*dropped)(0), 0.6f, 0.02f);
  EXPECT_NEAR((*dropped)(1), 0.3f, 0.02f);
  EXPECT_GT(std::fabs((*misread)(0) - 0.6f), 0.1f);  // the garbage does pull the plain fit
}

TEST(UserDrivenTest, PredictedFlowIsTheBasisMixAndItsInverse) {
  const MuscleBasis basis = ProjectMuscleFields(GridFields(), ModelProjection{});
  const std::vector<int> outputs = {kJawOpen, kZygomaticMajorL};
  const Eigen::Vector2f a(1.5f, 1.0f);
  const cv::Size size(kSize, kSize);
  const cv::Mat forward = PredictedFlow(basis, outputs, a, size, false);
  const cv::Mat backward = PredictedFlow(basis, outputs, a, size, true);
  ASSERT_EQ(forward.type(), CV_32FC2);
  ASSERT_EQ(forward.size(), size);
  float worst_forward = 0, worst_round_trip = 0;
  for (int y = 15; y < kSize - 15; ++y) {
    for (int x = 15; x < kSize - 15; ++x) {
      const Eigen::Vector2f truth =
          a(0) * Field(kJawOpen, x, y) + a(1) * Field(kZygomaticMajorL, x, y);
      const cv::Vec2f f = forward.at<cv::Vec2f>(y, x);
      worst_forward = std::max(worst_forward, (Eigen::Vector2f(f[0], f[1]) - truth).norm());
      // Backward at the target (nearest pixel) brings the point back.
      const int qx = static_cast<int>(std::lround(x + f[0])),
                qy = static_cast<int>(std::lround(y + f[1]));
      const cv::Vec2f b = backward.at<cv::Vec2f>(qy, qx);
      worst_round_trip =
          std::max(worst_round_trip, Eigen::Vector2f(f[0] + b[0], f[1] + b[1]).norm());
    }
  }
  std::printf(
      "predicted flow: worst error %.3f px, worst round trip %.3f px (peak motion 7.5 px)\n",
      worst_forward, worst_round_trip);
  // The Gaussian spread (sigma 3 px) flattens the fields' peaks by ~5 %.
  EXPECT_LT(worst_forward, 0.4f);
  EXPECT_LT(worst_round_trip, 1.0f);  // nearest-pixel lookup: up to ~0.7 px of field change
  // Far from every point (outside the grid) the prediction is zero.
  const cv::Mat far = PredictedFlow(basis, outputs, a, cv::Size(2 * kSize, 2 * kSize), false);
  EXPECT_EQ(far.at<cv::Vec2f>(2 * kSize - 1, 2 * kSize - 1), cv::Vec2f(0, 0));
}

TEST(UserDrivenTest, GuidedFlowRefinesAnUnderReadGuess) {
  // A jaw opening 3x the field (15 px at the chin), with a basis whose jaw
  // field is 3x too so that it is activation 1; the guess is 0.6 of it: the
  // guided flow reads the rest and the fit on it finds the full jaw.
  const cv::Mat tex = Texture();
  cv::Mat neutral8, view8;
  tex.convertTo(neutral8, CV_8U);
  Deform(tex, 3.0f, 0.0f).convertTo(view8, CV_8U);
  MuscleBasis basis = ProjectMuscleFields(GridFields(), ModelProjection{});
  basis.fields.col(kJawOpen) *= 3.0;
  const std::vector<int> outputs = {kJawOpen};
  const cv::Rect2f window(10, 30, 100, 85);
  auto unguided = FitActivations(basis, DenseFlow(neutral8, view8), window, outputs);
  const cv::Mat guess =
      PredictedFlow(basis, outputs, Eigen::VectorXf::Constant(1, 0.6f), neutral8.size(), false);
  auto guided = FitActivations(basis, DenseFlowFrom(neutral8, view8, guess), window, outputs);
  ASSERT_TRUE(unguided.ok() && guided.ok());
  std::printf("jaw 1.0 (15 px): unguided %.3f, guided from 0.6: %.3f\n", (*unguided)(0),
              (*guided)(0));
  EXPECT_NEAR((*guided)(0), 1.0f, kActivationTolerance);
  // A zero guess is the plain flow.
  const cv::Mat zero(neutral8.size(), CV_32FC2, cv::Scalar(0, 0));
  EXPECT_EQ(
      cv::norm(DenseFlowFrom(neutral8, view8, zero), DenseFlow(neutral8, view8), cv::NORM_INF),
      0.0);
}

TEST(UserDrivenTest, WindowWithoutModelPointsIsRefused) {
  const MuscleBasis basis = ProjectMuscleFields(GridFields(), ModelProjection{});
  const cv::Mat flow(kSize, kSize, CV_32FC2, cv::Scalar(0, 0));
  EXPECT_FALSE(FitActivations(basis, flow, cv::Rect2f(-50, -50, 10, 10), {kJawOpen}).ok());
  EXPECT_FALSE(FitActivations(basis, flow, cv::Rect2f(0, 0, kSize, kSize), {kHeadTx}).ok());
}

TEST(UserDrivenTest, CanonicalFaceUndoesTheFaceTransform) {
  cv::Mat img(200, 200, CV_8U, cv::Scalar(0));
  cv::circle(img, cv::Point(130, 90), 6, cv::Scalar(255), -1);
  // Face centred at (120, 100), scale 2: canonical (c + (5, -5)) ↔ image (130, 90).
  const cv::Mat canon = CanonicalFace(img, RegionTransform{120, 100, 2.0f, 0.0f}, cv::Size(41, 41));
  const cv::Moments m = cv::moments(canon);
  ASSERT_GT(m.m00, 0);
  EXPECT_NEAR(m.m10 / m.m00, 25, 0.5);
  EXPECT_NEAR(m.m01 / m.m00, 15, 0.5);
}

}  // namespace
}  // namespace mimic
