// Tracker behaviour on the still-photo synthetic actor: following a moving,
// scaling, rolling face; lighting invariance of the scores; view
// clustering of a neutral -> smile -> surprise clip.
#include "sender/track/tracker.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "tests/sender/track/still_actor.h"

namespace mimic {
namespace {

using testing::MakeActor;
using testing::Neutral;
using testing::RoiOf;

constexpr float kPi = 3.14159265f;
constexpr float kMaxPositionErrorPx = 2.0f;
constexpr float kScoreTolerance = 0.02f;
constexpr float kMaxPartErrorPx = 2.0f;

TrackerOptions RoiOptions() {
  TrackerOptions o;
  o.roi = RoiOf(Neutral());
  return o;
}

// Runs the tracker over the actor's frames; returns the largest distance
// between the tracked face centre and the true one. Also checks that the
// selected unit's scale and roll are within one lattice step of the truth
// and that each part window stays on its feature (where the true pose puts
// the part's initial offset).
float MaxTrackingError(const std::function<ActorState(int64_t)>& script, int frames,
                       float* worst_score = nullptr, float* worst_part = nullptr) {
  auto actor = MakeActor(script, frames);
  auto tracker = Tracker::Create(RoiOptions());
  EXPECT_TRUE(tracker.ok()) << tracker.status().ToString();
  float worst = 0.0f, lowest = 1.0f, part_worst = 0.0f;
  const float scale_step = (*tracker)->options().lattice.scale_step;
  const float roll_step = (*tracker)->options().lattice.roll_step;
  while (!actor->AtEnd()) {
    auto frame = actor->Next();
    EXPECT_TRUE(frame.ok());
    auto state = (*tracker)->Process(*frame);
    EXPECT_TRUE(state.ok());
    EXPECT_TRUE(state->face_found) << "frame " << frame->index;
    const TruePose& truth = frame->truth->pose;
    const float err = std::hypot(state->face.tx - truth.tx, state->face.ty - truth.ty);
    worst = std::max(worst, err);
    lowest = std::min(lowest, state->confidence);
    EXPECT_LE(std::abs(std::log(state->face.scale / truth.scale)), std::log(scale_step) + 1e-3f)
        << "frame " << frame->index;
    EXPECT_LE(std::abs(state->face.roll - truth.roll), roll_step + 1e-3f)
        << "frame " << frame->index;
    RegionTransform true_face{truth.tx, truth.ty, truth.scale, truth.roll};
    for (int r = 1; r < kNumFaceRegions; ++r) {
      const RegionTransform expected = (*tracker)->PartPrior(static_cast<FaceRegion>(r), true_face);
      const RegionTransform& got = state->regions[r].transform;
      part_worst = std::max(part_worst, std::hypot(got.tx - expected.tx, got.ty - expected.ty));
    }
  }
  if (worst_score) *worst_score = lowest;
  if (worst_part) *worst_part = part_worst;
  return worst;
}

TEST(TrackerTest, FollowsTranslationOfThirtyPixels) {
  float lowest = 0, part = 0;
  const float err = MaxTrackingError(
      [](int64_t i) {
        ActorState s = Neutral();
        const float a = 2.0f * kPi * i / 90.0f;
        s.pose.tx += 30.0f * std::sin(a);
        s.pose.ty += 30.0f * std::sin(2.0f * a);
        return s;
      },
      91, &lowest, &part);
  std::printf("translation: max position error %.2f px (parts %.2f px), lowest score %.3f\n", err,
              part, lowest);
  EXPECT_LE(err, kMaxPositionErrorPx);
  EXPECT_LE(part, kMaxPartErrorPx);
}

TEST(TrackerTest, FollowsScaleOfFifteenPercent) {
  float lowest = 0, part = 0;
  const float err = MaxTrackingError(
      [](int64_t i) {
        ActorState s = Neutral();
        s.pose.scale = 1.0f + 0.15f * std::sin(2.0f * kPi * i / 60.0f);
        return s;
      },
      61, &lowest, &part);
  std::printf("scale: max position error %.2f px (parts %.2f px), lowest score %.3f\n", err, part,
              lowest);
  EXPECT_LE(err, kMaxPositionErrorPx);
  EXPECT_LE(part, kMaxPartErrorPx);
}

TEST(TrackerTest, FollowsRollOfTenDegrees) {
  float lowest = 0, part = 0;
  const float err = MaxTrackingError(
      [](int64_t i) {
        ActorState s = Neutral();
        s.pose.roll = 10.0f * kPi / 180.0f * std::sin(2.0f * kPi * i / 60.0f);
        return s;
      },
      61, &lowest, &part);
  std::printf("roll: max position error %.2f px (parts %.2f px), lowest score %.3f\n", err, part,
              lowest);
  EXPECT_LE(err, kMaxPositionErrorPx);
  EXPECT_LE(part, kMaxPartErrorPx);
}

TEST(TrackerTest, FollowsCombinedMotionWithNoise) {
  float lowest = 0, part = 0;
  const float err = MaxTrackingError(
      [](int64_t i) {
        ActorState s = Neutral();
        const float a = 2.0f * kPi * i / 120.0f;
        s.pose.tx += 30.0f * std::sin(a);
        s.pose.ty += 20.0f * std::cos(a) - 20.0f;
        s.pose.scale = 1.0f + 0.15f * std::sin(2.0f * a);
        s.pose.roll = 10.0f * kPi / 180.0f * std::sin(3.0f * a);
        s.noise_sigma = 3.0f;
        return s;
      },
      121, &lowest, &part);
  std::printf("combined: max position error %.2f px (parts %.2f px), lowest score %.3f\n", err,
              part, lowest);
  EXPECT_LE(err, kMaxPositionErrorPx);
  EXPECT_LE(part, kMaxPartErrorPx);
}

// Neutral, smile and surprise, each held for `hold` frames, switching
// abruptly; mild sensor noise and a slow drift so frames are never equal.
ActorState ExpressionClip(int64_t i, int hold) {
  ActorState s = Neutral();
  const int phase = static_cast<int>(i / hold);
  s.smile = phase == 1 ? 1.0f : 0.0f;
  s.surprise = phase == 2 ? 1.0f : 0.0f;
  s.pose.tx += 0.1f * i;
  s.noise_sigma = 2.0f;
  return s;
}

struct Trained {
  std::unique_ptr<Tracker> tracker;
  std::unique_ptr<StillActorSource> actor;
};

Trained TrainOnExpressions(int hold) {
  Trained t;
  t.actor = MakeActor([hold](int64_t i) { return ExpressionClip(i, hold); }, 3 * hold);
  TrackerOptions o = RoiOptions();
  o.learn = true;
  o.theta = 0.7f;
  auto tracker = Tracker::Create(o);
  EXPECT_TRUE(tracker.ok());
  t.tracker = std::move(tracker).value();
  while (!t.actor->AtEnd()) {
    auto frame = t.actor->Next();
    EXPECT_TRUE(frame.ok());
    auto state = t.tracker->Process(*frame);
    EXPECT_TRUE(state.ok() && state->face_found);
  }
  return t;
}

// Paper §3: clustering a neutral/smile/surprise sequence with theta = 0.7
// finds one view per expression. On the photo actor the expressions change
// the mouth far more than the whole face (whose scores stay above 0.75, so
// the full face keeps its single view); the mouth region shows the
// three-view result.
TEST(TrackerClusteringTest, NeutralSmileSurpriseGivesThreeMouthViews) {
  constexpr int kHold = 12;
  Trained t = TrainOnExpressions(kHold);
  const auto& mouth = t.tracker->network(FaceRegion::kMouth);
  EXPECT_EQ(mouth.num_views(), 3);
  std::printf("views after clustering: face %d, eyes %d/%d, brows %d/%d, mouth %d\n",
              t.tracker->network(FaceRegion::kFace).num_views(),
              t.tracker->network(FaceRegion::kLeftEye).num_views(),
              t.tracker->network(FaceRegion::kRightEye).num_views(),
              t.tracker->network(FaceRegion::kLeftBrow).num_views(),
              t.tracker->network(FaceRegion::kRightBrow).num_views(), mouth.num_views());

  // Replaying the clip without learning: every frame of every region has a
  // view at or above theta, and the mouth's best view is the expression's.
  t.tracker->set_learning(false);
  auto replay = MakeActor([](int64_t i) { return ExpressionClip(i, kHold); }, 3 * kHold, 7);
  while (!replay->AtEnd()) {
    auto frame = replay->Next();
    ASSERT_TRUE(frame.ok());
    auto state = t.tracker->Process(*frame);
    ASSERT_TRUE(state.ok());
    ASSERT_TRUE(state->face_found);
    for (int r = 0; r < kNumFaceRegions; ++r) {
      EXPECT_GE(state->x[r].maxCoeff(), 0.7f)
          << FaceRegionName(static_cast<FaceRegion>(r)) << " frame " << frame->index;
    }
    EXPECT_EQ(state->StateOf(FaceRegion::kMouth).best_view, frame->index / kHold)
        << "frame " << frame->index;
  }
}

// Normalized correlation ignores gain and offset: every region's whole X
// (all views, after clustering) moves by at most 0.02 under gain 0.7-1.3
// and offset -30..+30 grey levels.
TEST(TrackerLightingTest, ScoresInvariantToGainAndOffset) {
  Trained t = TrainOnExpressions(8);
  t.tracker->set_learning(false);
  float worst = 0.0f;
  for (int expression = 0; expression < 3; ++expression) {
    ActorState base = Neutral();
    base.smile = expression == 1 ? 1.0f : 0.0f;
    base.surprise = expression == 2 ? 1.0f : 0.0f;
    auto reference = t.tracker->Process(t.actor->Render(base));
    ASSERT_TRUE(reference.ok() && reference->face_found);
    struct Light {
      float gain, offset;
    };
    for (const Light l :
         {Light{0.7f, 0}, Light{0.85f, 0}, Light{1.15f, 0}, Light{1.3f, 0}, Light{1, -30},
          Light{1, -15}, Light{1, 15}, Light{1, 30}, Light{0.7f, 30}, Light{1.3f, -30}}) {
      ActorState lit = base;
      lit.gain = l.gain;
      lit.offset = l.offset;
      auto state = t.tracker->Process(t.actor->Render(lit));
      ASSERT_TRUE(state.ok() && state->face_found);
      for (int r = 0; r < kNumFaceRegions; ++r) {
        ASSERT_EQ(state->x[r].size(), reference->x[r].size());
        const float d = (state->x[r] - reference->x[r]).cwiseAbs().maxCoeff();
        worst = std::max(worst, d);
        EXPECT_LE(d, kScoreTolerance) << FaceRegionName(static_cast<FaceRegion>(r)) << " gain "
                                      << l.gain << " offset " << l.offset;
      }
    }
  }
  std::printf("largest score change under lighting: %.4f\n", worst);
}

// Without a manual ROI the face cascade starts tracking; when the face
// leaves (frames of plain noise), face_found drops within lost_frames
// frames, and when it comes back elsewhere the locator re-acquires it and
// the network locks on to the same point of the face as before.
TEST(TrackerLossTest, LosesTheFaceAndReacquiresIt) {
  auto actor = MakeActor([](int64_t) { return Neutral(); }, 1);
  TrackerOptions o;
  o.lost_frames = 3;
  auto created = Tracker::Create(o);
  ASSERT_TRUE(created.ok()) << created.status().ToString();
  Tracker& tracker = **created;
  int64_t index = 0;
  // Tracked minus true centre: where on the face the cascade's box put the
  // window centre (the actor's truth is the still's own cascade box).
  cv::Point2f offset(0, 0);
  auto present = [&](float dx, int frames, bool record) {
    for (int i = 0; i < frames; ++i) {
      ActorState s = Neutral();
      s.pose.tx += dx;
      s.noise_sigma = 2.0f;
      const Frame f = actor->Render(s, index++);
      auto state = tracker.Process(f);
      ASSERT_TRUE(state.ok());
      ASSERT_TRUE(state->face_found) << "frame " << f.index;
      const cv::Point2f d(state->face.tx - s.pose.tx, state->face.ty - s.pose.ty);
      if (record && i == 0) offset = d;
      EXPECT_LE(cv::norm(d - offset), kMaxPositionErrorPx) << "frame " << f.index;
    }
  };
  present(0.0f, 10, true);
  EXPECT_EQ(tracker.relocalisations(), 1);

  cv::RNG rng(5);
  int last_found = -1;
  for (int i = 0; i < 10; ++i) {
    Frame empty;
    empty.grey = cv::Mat(240, 320, CV_8UC1);
    rng.fill(empty.grey, cv::RNG::UNIFORM, 90, 110);
    empty.index = index++;
    auto state = tracker.Process(empty);
    ASSERT_TRUE(state.ok());
    if (state->face_found) last_found = i;
  }
  EXPECT_LT(last_found, o.lost_frames - 1) << "still 'found' after lost_frames bad frames";

  present(25.0f, 10, false);
  EXPECT_EQ(tracker.relocalisations(), 2);
}

// A video reopened at its start after calibration: the face is somewhere
// else than where the tracker last saw it, beyond its search radius.
// After Relocalize() the next frame runs the locator and finds it there.
TEST(TrackerLossTest, RelocalizeFindsTheFaceWhereItIsNow) {
  auto actor = MakeActor([](int64_t) { return Neutral(); }, 1);
  auto created = Tracker::Create(TrackerOptions{});
  ASSERT_TRUE(created.ok()) << created.status().ToString();
  Tracker& tracker = **created;
  int64_t index = 0;
  auto at = [&](float dx) {
    ActorState s = Neutral();
    s.pose.tx += dx;
    s.noise_sigma = 2.0f;
    return tracker.Process(actor->Render(s, index++));
  };
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(at(-40.0f).ok());
  ASSERT_EQ(tracker.relocalisations(), 1);
  tracker.Relocalize();
  auto state = at(40.0f);
  ASSERT_TRUE(state.ok());
  EXPECT_TRUE(state->face_found);
  EXPECT_EQ(tracker.relocalisations(), 2);
  EXPECT_NEAR(state->face.tx, testing::kCentreX + 40.0f, 15.0f) << "not where it was: 80 px away";
}

}  // namespace
}  // namespace mimic
