// ViewClustering on the still-photo actor's mouth: a smile no stored view
// covers gets a view of its own, and nothing is cut when the caller says
// the face is not usable, when the region is full, or when a view already
// scores theta.
#include "sender/track/view_clustering.h"

#include <gtest/gtest.h>

#include "tests/sender/track/still_actor.h"

namespace mimic {
namespace {

using testing::kCentreX;
using testing::kCentreY;
using testing::MakeActor;
using testing::Neutral;

// The mouth window of the actor at rest (level-0 pixels).
const RegionTransform kMouth{kCentreX, kCentreY + 38.0f, 1.0f, 0.0f};

struct Frames {
  ImagePyramid neutral, smile;
};

Frames MakeFrames(int levels) {
  auto actor = MakeActor(
      [](int64_t i) {
        ActorState s = Neutral();
        s.smile = i == 0 ? 0.0f : 1.0f;
        return s;
      },
      2);
  EXPECT_NE(actor, nullptr);
  Frames f;
  f.neutral.Build(actor->Next()->grey, levels);
  f.smile.Build(actor->Next()->grey, levels);
  return f;
}

CorrelationNetwork MouthNetwork() {
  NetworkConfig config;
  config.window = cv::Size(50, 40);
  config.search_pose = false;
  return CorrelationNetwork(config);
}

TEST(ViewClusteringTest, ASmileNoViewCoversGetsItsOwnView) {
  CorrelationNetwork net = MouthNetwork();
  const Frames f = MakeFrames(net.levels_needed());
  net.AddView(f.neutral, kMouth);
  const NetworkResult first = net.Search(f.smile, kMouth, 4.0f);
  ASSERT_TRUE(first.valid);
  ASSERT_LT(first.best_score, 0.95f);
  const ViewClustering clustering({.theta = 0.95f, .max_views = 12});
  const NetworkResult res = clustering.Update(net, f.smile, kMouth, 4.0f, first, &kMouth, true);
  EXPECT_EQ(net.num_views(), 2);
  EXPECT_EQ(res.x.size(), 2);
  EXPECT_EQ(res.best_view, 1);
  EXPECT_GT(res.best_score, 0.95f);
}

TEST(ViewClusteringTest, NothingIsCutUnlessAllowedAndNeeded) {
  CorrelationNetwork net = MouthNetwork();
  const Frames f = MakeFrames(net.levels_needed());
  net.AddView(f.neutral, kMouth);
  const NetworkResult first = net.Search(f.smile, kMouth, 4.0f);
  // Not face-like enough to learn from.
  ViewClustering({.theta = 0.95f}).Update(net, f.smile, kMouth, 4.0f, first, &kMouth, false);
  EXPECT_EQ(net.num_views(), 1);
  // Not found in the previous frame: nowhere to cut.
  ViewClustering({.theta = 0.95f}).Update(net, f.smile, kMouth, 4.0f, first, nullptr, true);
  EXPECT_EQ(net.num_views(), 1);
  // The region is full.
  ViewClustering({.theta = 0.95f, .max_views = 1})
      .Update(net, f.smile, kMouth, 4.0f, first, &kMouth, true);
  EXPECT_EQ(net.num_views(), 1);
  // A view already scores theta.
  ViewClustering({.theta = first.best_score - 0.01f})
      .Update(net, f.smile, kMouth, 4.0f, first, &kMouth, true);
  EXPECT_EQ(net.num_views(), 1);
}

}  // namespace
}  // namespace mimic
