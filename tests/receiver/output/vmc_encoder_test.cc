#include "receiver/output/vmc_encoder.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mimic {
namespace {

constexpr float kTolerance = 1e-5f;

TEST(VmcEncoderTest, ArkitFrameSplitsIntoBundlesUnderTheLimit) {
  const VmcEncoder enc(BlendshapeNames::kArkit);
  MotorVector y = NeutralMotorVector();
  y[kJawOpen] = 0.7f;
  const auto d = enc.Encode(y, true, 0, OscTimeTagNow());
  ASSERT_GE(d.size(), 3u);  // 52 names do not fit one datagram
  for (const auto& b : d) {
    EXPECT_LT(b.size(), kMaxVmcDatagramBytes);
    EXPECT_EQ(b.substr(0, 8), std::string("#bundle\0", 8));
    EXPECT_EQ(b.size() % 4, 0u);
  }
  // Every bundle of a frame carries the frame's time tag.
  for (const auto& b : d) EXPECT_EQ(b.substr(8, 8), d[0].substr(8, 8));
  // Apply closes the frame: it is in the last bundle.
  EXPECT_NE(d.back().find("/VMC/Ext/Blend/Apply"), std::string::npos);
  EXPECT_EQ(d.front().find("/VMC/Ext/Blend/Apply"), std::string::npos);
}

TEST(VmcEncoderTest, VrmFrameIsOneBundle) {
  const VmcEncoder enc(BlendshapeNames::kVrm);
  EXPECT_EQ(enc.Encode(NeutralMotorVector(), true, 0, 0).size(), 1u);
}

TEST(HeadPoseTest, RestIsIdentityAtTheCalibratedPlace) {
  const VmcPose p = HeadPose(NeutralMotorVector());
  EXPECT_NEAR(p.rotation.w(), 1.f, kTolerance);
  EXPECT_NEAR(p.position.norm(), 0.f, kTolerance);
}

TEST(HeadPoseTest, TurnsAndTiltsGoToTheAvatarsOwnSide) {
  MotorVector y = NeutralMotorVector();
  y[kHeadYaw] = 0.4f;  // to the subject's left
  const Eigen::Vector3f fwd = HeadPose(y).rotation * Eigen::Vector3f::UnitZ();
  EXPECT_LT(fwd.x(), -0.3f);  // the avatar (facing +z) turns to -x, its left
  EXPECT_NEAR(HeadPose(y).rotation.norm(), 1.f, kTolerance);
  y = NeutralMotorVector();
  y[kHeadPitch] = 0.3f;  // chin down
  EXPECT_LT((HeadPose(y).rotation * Eigen::Vector3f::UnitZ()).y(), -0.2f);
  y = NeutralMotorVector();
  y[kHeadScale] = 2.f;  // twice as big: nearer the camera
  EXPECT_NEAR(HeadPose(y).position.z(), 0.5f * kViewDistanceM, kTolerance);
}

}  // namespace
}  // namespace mimic
