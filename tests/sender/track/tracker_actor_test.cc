// The must-show tests on the synthetic actor (the face model
// rendered with OpenGL, ground truth with every frame): view clustering of
// a neutral -> smile -> surprise clip, tracking under translation, scale
// and roll, and lighting invariance of the scores.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "sender/track/tracker.h"
#include "tests/sender/track/synthetic_actor.h"

namespace mimic {
namespace {

using testing::Expression;
using testing::MakeSyntheticActor;

constexpr float kPi = 3.14159265f;
constexpr float kTheta = 0.7f;
constexpr float kMaxPositionErrorPx = 2.0f;
constexpr float kScoreTolerance = 0.02f;

class TrackerActorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    probe_ = MakeSyntheticActor([](int64_t) { return ActorFrame{}; }, 1);
    ASSERT_NE(probe_, nullptr);
    auto neutral = probe_->Render(Expression("neutral"));
    ASSERT_TRUE(neutral.ok());
    centre_ = cv::Point2f(neutral->truth->pose.tx, neutral->truth->pose.ty);
  }
  TrackerOptions Options() const {
    TrackerOptions o;
    o.roi = testing::RoiAround(centre_.x, centre_.y);
    return o;
  }
  std::unique_ptr<SyntheticActorSource> probe_;
  cv::Point2f centre_;
};

// Pose in the motor vector's units: tx, ty are fractions of the frame.
ActorFrame Posed(float dx_px, float dy_px, float scale, float roll_deg, const char* expression) {
  ActorFrame f = Expression(expression);
  f.y[kHeadTx] = dx_px / 320.0f;
  f.y[kHeadTy] = dy_px / 240.0f;
  f.y[kHeadScale] = scale;
  f.y[kHeadRoll] = roll_deg * kPi / 180.0f;
  f.noise_sigma = 2.0f;
  return f;
}

// The face translated +-30 px, scaled +-15 % and rolled +-10 degrees (one
// motion at a time, then all together): the tracked face centre stays
// within 2 px of the rendered one.
TEST_F(TrackerActorTest, FollowsTranslationScaleAndRoll) {
  constexpr int kFrames = 60;
  struct Motion {
    const char* name;
    float dx, dy, ds, droll;
  };
  for (const Motion m : {Motion{"translation", 30, 30, 0, 0}, Motion{"scale", 0, 0, 0.15f, 0},
                         Motion{"roll", 0, 0, 0, 10}, Motion{"combined", 30, 20, 0.15f, 10}}) {
    auto tracker = Tracker::Create(Options());
    ASSERT_TRUE(tracker.ok());
    auto actor = MakeSyntheticActor(
        [m](int64_t i) {
          const float a = 2.0f * kPi * i / kFrames;
          return Posed(m.dx * std::sin(a), m.dy * std::sin(2 * a), 1.0f + m.ds * std::sin(a),
                       m.droll * std::sin(3 * a), "neutral");
        },
        kFrames + 1);
    ASSERT_NE(actor, nullptr);
    float worst = 0.0f;
    while (!actor->AtEnd()) {
      auto frame = actor->Next();
      ASSERT_TRUE(frame.ok()) << frame.status().ToString();
      auto state = (*tracker)->Process(*frame);
      ASSERT_TRUE(state.ok());
      ASSERT_TRUE(state->face_found) << m.name << " frame " << frame->index;
      const TruePose& t = frame->truth->pose;
      worst = std::max(worst, std::hypot(state->face.tx - t.tx, state->face.ty - t.ty));
    }
    std::printf("synthetic actor, %s: max face position error %.2f px\n", m.name, worst);
    EXPECT_LE(worst, kMaxPositionErrorPx) << m.name;
  }
}

// Gain 0.7-1.3 and offset -30..+30 grey levels move no region's score by
// more than 0.02 (every view, after clustering the expressions).
TEST_F(TrackerActorTest, ScoresInvariantToGainAndOffset) {
  TrackerOptions o = Options();
  o.learn = true;
  o.theta = 0.95f;  // several views per region, so X has more than one entry
  auto tracker = Tracker::Create(o);
  ASSERT_TRUE(tracker.ok());
  for (const char* e : {"neutral", "smile", "surprise", "neutral"}) {
    ASSERT_TRUE((*tracker)->Process(*probe_->Render(Expression(e))).ok());
  }
  (*tracker)->set_learning(false);
  float worst = 0.0f;
  for (const char* e : {"neutral", "smile", "surprise"}) {
    auto reference = (*tracker)->Process(*probe_->Render(Expression(e)));
    ASSERT_TRUE(reference.ok() && reference->face_found);
    struct Light {
      float gain, offset;
    };
    for (const Light l : {Light{0.7f, 0}, Light{1.3f, 0}, Light{1, -30}, Light{1, 30},
                          Light{0.7f, 30}, Light{1.3f, -30}}) {
      ActorFrame lit = Expression(e);
      lit.gain = l.gain;
      lit.offset = l.offset;
      auto state = (*tracker)->Process(*probe_->Render(lit));
      ASSERT_TRUE(state.ok() && state->face_found);
      for (int r = 0; r < kNumFaceRegions; ++r) {
        ASSERT_EQ(state->x[r].size(), reference->x[r].size());
        const float d = (state->x[r] - reference->x[r]).cwiseAbs().maxCoeff();
        worst = std::max(worst, d);
        EXPECT_LE(d, kScoreTolerance) << e << " " << FaceRegionName(static_cast<FaceRegion>(r))
                                      << " gain " << l.gain << " offset " << l.offset;
      }
    }
  }
  std::printf("synthetic actor: largest score change under lighting %.4f\n", worst);
}

const char* const kClip[] = {"neutral", "smile", "surprise"};
constexpr int kHold = 8;

ActorFrame ClipFrame(int64_t i) {
  ActorFrame f = Expression(kClip[i / kHold]);
  f.noise_sigma = 2.0f;
  return f;
}

// Clustering spans the training clip (paper §3): after learning at theta =
// 0.7, replaying it finds a view >= theta in every region on every frame.
TEST_F(TrackerActorTest, ClusteredViewsSpanTheTrainingClip) {
  TrackerOptions o = Options();
  o.learn = true;
  o.theta = kTheta;
  auto tracker = Tracker::Create(o);
  ASSERT_TRUE(tracker.ok());
  auto train = MakeSyntheticActor(ClipFrame, 3 * kHold);
  ASSERT_NE(train, nullptr);
  while (!train->AtEnd()) ASSERT_TRUE((*tracker)->Process(*train->Next()).ok());
  std::printf("synthetic actor, views at theta %.2f:", kTheta);
  for (int r = 0; r < kNumFaceRegions; ++r) {
    std::printf(" %s %d", FaceRegionName(static_cast<FaceRegion>(r)),
                (*tracker)->network(static_cast<FaceRegion>(r)).num_views());
  }
  std::printf("\n");
  (*tracker)->set_learning(false);
  auto replay = MakeSyntheticActor(ClipFrame, 3 * kHold, 9);
  while (!replay->AtEnd()) {
    auto frame = replay->Next();
    auto state = (*tracker)->Process(*frame);
    ASSERT_TRUE(state.ok() && state->face_found);
    for (int r = 0; r < kNumFaceRegions; ++r) {
      EXPECT_GE(state->x[r].maxCoeff(), kTheta)
          << FaceRegionName(static_cast<FaceRegion>(r)) << " frame " << frame->index;
    }
  }
}

// Clustering cuts one full-face view per expression of the clip (neutral,
// smile, surprise), and replaying the clip finds a view >= theta on every
// frame. At theta 0.75: the closed and the dropped-jaw mouth share the dark
// line of the face's oral fissure (common/render/materials.h), and surprise
// scores 0.72 against neutral over the whole face. This rests on a face whose smile and
// surprise change enough of the whole face (common/face: cheek pad, teeth,
// narrowed eyes, nasolabial fold and crow's feet; raised brows, forehead
// lines, dropped jaw); at the end of each hold the test prints the
// full-face scores against every view cut so far (neutral, smile, ...).
TEST_F(TrackerActorTest, NeutralSmileSurpriseGivesThreeFullFaceViews) {
  constexpr float kClipTheta = 0.75f;
  TrackerOptions o = Options();
  o.learn = true;
  o.theta = kClipTheta;
  auto tracker = Tracker::Create(o);
  ASSERT_TRUE(tracker.ok());
  auto train = MakeSyntheticActor(ClipFrame, 3 * kHold);
  ASSERT_NE(train, nullptr);
  while (!train->AtEnd()) {
    auto frame = train->Next();
    ASSERT_TRUE(frame.ok());
    auto state = (*tracker)->Process(*frame);
    ASSERT_TRUE(state.ok());
    if (frame->index % kHold == kHold - 1) {
      std::printf("%s: full-face scores against the views", kClip[frame->index / kHold]);
      for (int v = 0; v < state->x[0].size(); ++v) {
        std::printf(" %s %.3f", v < 3 ? kClip[v] : "extra", state->x[0][v]);
      }
      std::printf("\n");
    }
  }
  EXPECT_EQ((*tracker)->network(FaceRegion::kFace).num_views(), 3);
  (*tracker)->set_learning(false);
  auto replay = MakeSyntheticActor(ClipFrame, 3 * kHold, 9);
  while (!replay->AtEnd()) {
    auto state = (*tracker)->Process(*replay->Next());
    ASSERT_TRUE(state.ok() && state->face_found);
    EXPECT_GE(state->x[0].maxCoeff(), kClipTheta);
  }
}

}  // namespace
}  // namespace mimic
