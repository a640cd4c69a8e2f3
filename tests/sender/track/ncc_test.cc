// The correlation unit and the network's search, against direct formulas
// and against the brute-force reference.
#include "sender/track/ncc.h"

#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "sender/track/correlation_network.h"
#include "sender/track/pyramid.h"
#include "tests/sender/track/still_actor.h"

namespace mimic {
namespace {

constexpr float kTolerance = 1e-4f;

cv::Mat RandomImage(int rows, int cols, uint64_t seed) {
  cv::Mat m(rows, cols, CV_32F);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0.0, 200.0);
  cv::GaussianBlur(m, m, cv::Size(5, 5), 1.0);
  return m;
}

// Weighted zero-mean NCC written out directly.
double DirectNcc(const cv::Mat& t, const cv::Mat& w, const cv::Mat& p) {
  double sw = 0, st = 0, sp = 0;
  for (int i = 0; i < t.rows * t.cols; ++i) {
    sw += w.at<float>(i);
    st += w.at<float>(i) * t.at<float>(i);
    sp += w.at<float>(i) * p.at<float>(i);
  }
  const double mt = st / sw, mp = sp / sw;
  double num = 0, vt = 0, vp = 0;
  for (int i = 0; i < t.rows * t.cols; ++i) {
    const double a = t.at<float>(i) - mt, b = p.at<float>(i) - mp, ww = w.at<float>(i);
    num += ww * a * b;
    vt += ww * a * a;
    vp += ww * b * b;
  }
  return num / std::sqrt(vt * vp);
}

TEST(NccTest, MatchesTheDirectWeightedFormula) {
  const cv::Mat image = RandomImage(40, 50, 1);
  const cv::Mat t = RandomImage(11, 13, 2);
  cv::Mat w = RandomImage(11, 13, 3) / 200.0f;
  w(cv::Rect(0, 0, 3, 3)).setTo(0.0f);  // a cut-off corner, like a rotated unit
  const UnitTemplate u = MakeUnitTemplate(t, w);
  ASSERT_TRUE(u.valid);
  for (auto [x, y] : {std::pair{6, 5}, {20, 20}, {43, 34}}) {
    const cv::Mat patch = image(cv::Rect(x - 6, y - 5, 13, 11)).clone();
    EXPECT_NEAR(Score(u, image, x, y), DirectNcc(t, w, patch), kTolerance);
  }
}

TEST(NccTest, IdenticalPatchScoresOneWhateverTheGainAndOffset) {
  const cv::Mat image = RandomImage(30, 30, 4);
  const cv::Mat t = image(cv::Rect(5, 7, 15, 9)).clone();
  const UnitTemplate u = MakeUnitTemplate(t, cv::Mat::ones(t.size(), CV_32F));
  EXPECT_NEAR(Score(u, image, 12, 11), 1.0f, kTolerance);
  const cv::Mat lit = image * 1.3 - 40.0;
  EXPECT_NEAR(Score(u, lit, 12, 11), 1.0f, kTolerance);
  const cv::Mat inverted = -image;
  EXPECT_NEAR(Score(u, inverted, 12, 11), -1.0f, kTolerance);
}

TEST(NccTest, OutOfBoundsFlatAndTexturelessCases) {
  const cv::Mat image = RandomImage(30, 30, 5);
  const cv::Mat t = image(cv::Rect(0, 0, 9, 9)).clone();
  const UnitTemplate u = MakeUnitTemplate(t, cv::Mat::ones(t.size(), CV_32F));
  EXPECT_EQ(Score(u, image, 3, 15), -1.0f);  // sticks out on the left
  EXPECT_EQ(Score(u, image, 26, 15), -1.0f);
  const cv::Mat flat(30, 30, CV_32F, cv::Scalar(7.0f));
  EXPECT_EQ(Score(u, flat, 15, 15), 0.0f);
  const UnitTemplate blank =
      MakeUnitTemplate(cv::Mat(9, 9, CV_32F, cv::Scalar(3.0f)), cv::Mat::ones(9, 9, CV_32F));
  EXPECT_FALSE(blank.valid);
  EXPECT_EQ(Score(blank, image, 15, 15), -1.0f);
}

// Units sharing weights scored together equal each scored alone, for any
// number of them, with either kernel; a flat template among them still
// scores -1, a flat patch 0, and a position off the image -1 for all.
TEST(NccTest, SharedScoresEqualScoresAloneWithEitherKernel) {
  const NccKernel previous = ActiveNccKernel();
  const cv::Mat image = RandomImage(60, 70, 6);
  // A disc of weights: rows of uneven spans, as a rotated or elliptical unit.
  cv::Mat w(21, 27, CV_32F, cv::Scalar(0.0f));
  cv::ellipse(w, cv::Point(13, 10), cv::Size(12, 9), 0, 0, 360, cv::Scalar(1.0f), -1);
  std::vector<UnitTemplate> units;
  for (int v = 0; v < 9; ++v) units.push_back(MakeUnitTemplate(RandomImage(21, 27, 10 + v), w));
  units.push_back(MakeUnitTemplate(cv::Mat(21, 27, CV_32F, cv::Scalar(5.0f)), w));  // flat
  for (const UnitTemplate& u : units) ASSERT_TRUE(SameWeights(u, units[0]));
  EXPECT_FALSE(SameWeights(units[0], MakeUnitTemplate(RandomImage(21, 27, 9), w * 0.5f)));
  std::vector<const UnitTemplate*> ptrs;
  for (const UnitTemplate& u : units) ptrs.push_back(&u);
  for (const NccKernel kernel : {NccKernel::kPortable, NccKernel::kAvx2}) {
    if (!SetNccKernelForTesting(kernel)) continue;
    for (int n = 1; n <= static_cast<int>(units.size()); ++n) {
      for (auto [x, y] : {std::pair{13, 10}, {30, 31}, {56, 49}}) {
        std::vector<float> out(n);
        ScoreShared(ptrs.data(), n, image, x, y, out.data());
        for (int i = 0; i < n; ++i) {
          EXPECT_NEAR(out[i], Score(units[i], image, x, y), 1e-5f) << "n " << n << " unit " << i;
        }
      }
    }
    float out[10];
    ScoreShared(ptrs.data(), 10, image, 9, 30, out);  // sticks out on the left
    for (float m : out) EXPECT_EQ(m, -1.0f);
    const cv::Mat flat(60, 70, CV_32F, cv::Scalar(7.0f));
    ScoreShared(ptrs.data(), 10, flat, 30, 30, out);
    for (int i = 0; i < 9; ++i) EXPECT_EQ(out[i], 0.0f);
    EXPECT_EQ(out[9], -1.0f);
  }
  SetNccKernelForTesting(previous);
}

// A full-face network over the still actor with its neutral face as view 0,
// cut where the actor's face sits.
class NetworkSearchTest : public ::testing::Test {
 protected:
  NetworkSearchTest() : net(Config()) {}
  static NetworkConfig Config() {
    NetworkConfig config;
    config.window = cv::Size(111, 111);
    return config;
  }
  void SetUp() override {
    actor = testing::MakeActor([](int64_t) { return testing::Neutral(); }, 1);
    ASSERT_NE(actor, nullptr);
    net.AddView(PyramidOf(base), at);
  }
  // The pyramid of the actor in `state`.
  const ImagePyramid& PyramidOf(const ActorState& state) {
    pyramid.Build(actor->Render(state).grey, net.levels_needed());
    return pyramid;
  }

  std::unique_ptr<StillActorSource> actor;
  CorrelationNetwork net;
  ImagePyramid pyramid;
  const ActorState base = testing::Neutral();
  const RegionTransform at{base.pose.tx, base.pose.ty, 1.0f, 0.0f};
};

// The hybrid search finds the same place and the same best view as the
// exhaustive matchTemplate reference, with far fewer evaluations.
TEST_F(NetworkSearchTest, AgreesWithBruteForceReference) {
  ActorState smile = base;
  smile.smile = 1.0f;
  net.AddView(PyramidOf(smile), at);

  const CorrelationNetwork::DenseUnits dense = net.BuildDenseUnits();
  for (const float dx : {-9.0f, 4.0f, 12.0f}) {
    ActorState moved = smile;
    moved.pose.tx += dx;
    moved.pose.ty -= 0.5f * dx;
    moved.pose.scale = 1.07f;
    moved.pose.roll = 0.07f;
    PyramidOf(moved);
    const NetworkResult fast = net.Search(pyramid, at, 18.0f);
    const NetworkResult brute = net.SearchBruteForce(pyramid, dense, at, 18.0f);
    ASSERT_TRUE(fast.valid && brute.valid);
    EXPECT_EQ(fast.best_view, 1);
    EXPECT_EQ(brute.best_view, 1);
    EXPECT_NEAR(fast.transform.tx, moved.pose.tx, 2.0f);
    EXPECT_NEAR(fast.transform.ty, moved.pose.ty, 2.0f);
    EXPECT_NEAR(brute.transform.tx, moved.pose.tx, 4.0f);  // whole fine-level pixels
    EXPECT_NEAR(brute.transform.ty, moved.pose.ty, 4.0f);
    EXPECT_LT(fast.evaluations * 20, brute.evaluations);
    const NetworkResult unbatched = net.SearchUnbatched(pyramid, at, 18.0f);
    EXPECT_EQ(unbatched.best_view, fast.best_view);
    EXPECT_NEAR(unbatched.transform.tx, fast.transform.tx, 1e-3f);
    EXPECT_NEAR(unbatched.transform.ty, fast.transform.ty, 1e-3f);
    for (int v = 0; v < 2; ++v) EXPECT_NEAR(unbatched.x(v), fast.x(v), kTolerance);
  }
}

// A head rolled between the lattice's units (4 degrees apart) comes out
// between them, not on the nearest unit: a talking head's rolls are a few
// degrees, and on the lattice they streamed as steps.
TEST_F(NetworkSearchTest, RollBetweenLatticeUnits) {
  constexpr float kDegree = 0.0174533f;
  for (const float roll_deg : {-6.0f, -2.0f, 1.0f, 2.0f, 3.0f, 5.0f}) {
    ActorState turned = base;
    turned.pose.roll = roll_deg * kDegree;
    PyramidOf(turned);
    const NetworkResult r = net.Search(pyramid, at, 12.0f);
    ASSERT_TRUE(r.valid);
    EXPECT_NEAR(r.transform.roll, turned.pose.roll, 1.0f * kDegree) << roll_deg << " degrees";
    const NetworkResult u = net.SearchUnbatched(pyramid, at, 12.0f);
    EXPECT_NEAR(u.transform.roll, r.transform.roll, 1e-4f);
  }
}

}  // namespace
}  // namespace mimic
