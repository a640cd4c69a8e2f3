#include "common/motor/motor_set.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>

namespace mimic {
namespace {

TEST(MotorSetTest, IndicesMatchTablePositions) {
  for (int i = 0; i < kNumControls; ++i) EXPECT_EQ(Controls()[i].index, i);
}

TEST(MotorSetTest, NamesAreUniqueLowerSnakeCase) {
  std::set<std::string> names;
  for (const auto& c : Controls()) {
    const std::string name(c.name);
    EXPECT_TRUE(names.insert(name).second) << "duplicate " << name;
    for (char ch : name) EXPECT_TRUE((ch >= 'a' && ch <= 'z') || ch == '_') << name;
    EXPECT_FALSE(c.description.empty()) << name;
  }
}

TEST(MotorSetTest, MirrorPartnersAreMutualAndShareARegion) {
  for (const auto& c : Controls()) {
    ASSERT_GE(c.mirror, 0);
    ASSERT_LT(c.mirror, kNumControls);
    const auto& m = Info(c.mirror);
    EXPECT_EQ(m.mirror, c.index) << c.name;
    EXPECT_EQ(m.region, c.region) << c.name;
    EXPECT_EQ(m.min, c.min) << c.name;
    EXPECT_EQ(m.max, c.max) << c.name;
    if (c.side == Side::kMidline) {
      EXPECT_EQ(c.mirror, c.index) << c.name;
    } else {
      EXPECT_NE(c.mirror, c.index) << c.name;
      EXPECT_NE(m.side, c.side) << c.name;
      EXPECT_NE(m.side, Side::kMidline) << c.name;
    }
  }
}

TEST(MotorSetTest, SidedNamesEndInTheirSide) {
  for (const auto& c : Controls()) {
    const std::string name(c.name);
    const std::string tail = name.substr(name.size() - 2);
    const std::string expected = c.side == Side::kLeft    ? "_l"
                                 : c.side == Side::kRight ? "_r"
                                                          : "";
    if (expected.empty()) {
      EXPECT_TRUE(tail != "_l" && tail != "_r") << name;
    } else {
      EXPECT_EQ(tail, expected) << name;
    }
  }
}

TEST(MotorSetTest, RangesAreValidAndContainNeutral) {
  for (const auto& c : Controls()) {
    EXPECT_TRUE(std::isfinite(c.min) && std::isfinite(c.max)) << c.name;
    EXPECT_LT(c.min, c.max) << c.name;
    EXPECT_GE(c.neutral, c.min) << c.name;
    EXPECT_LE(c.neutral, c.max) << c.name;
  }
}

TEST(MotorSetTest, MusclesComeFirstAsUnitActivationsThenPose) {
  for (int i = 0; i < kNumControls; ++i) {
    const auto& c = Info(i);
    if (i < kNumMuscles) {
      EXPECT_NE(c.region, Region::kHead) << c.name;
      EXPECT_EQ(c.min, 0.0f) << c.name;
      EXPECT_EQ(c.max, 1.0f) << c.name;
      EXPECT_EQ(c.neutral, 0.0f) << c.name;
    } else {
      EXPECT_EQ(c.region, Region::kHead) << c.name;
    }
  }
  EXPECT_EQ(kNumMuscles, 24);
  EXPECT_EQ(kNumPose, 6);
}

TEST(MotorSetTest, IdIsPinnedSoTableChangesAreDeliberate) {
  // If this fails you changed the motor table: bump kMotorSetVersion and the
  // wire protocol version, then update this constant (docs/wire-format.md).
  EXPECT_EQ(MotorSetId(), 0x85fc2befu) << std::hex << "0x" << MotorSetId();
}

TEST(MotorSetTest, FindControlByName) {
  EXPECT_EQ(FindControl("jaw_open"), kJawOpen);
  EXPECT_EQ(FindControl("upper_eyelid_r"), kUpperEyelidR);
  EXPECT_FALSE(FindControl("nose_wiggle").has_value());
}

TEST(MotorSetTest, NeutralIsInRangeAndClampRepairsBadValues) {
  const MotorVector neutral = NeutralMotorVector();
  EXPECT_TRUE(IsInRange(neutral));
  EXPECT_EQ(neutral[kHeadScale], 1.0f);
  MotorVector bad = neutral;
  bad[kJawOpen] = 3.0f;
  bad[kZygomaticMajorL] = -1.0f;
  bad[kHeadRoll] = std::numeric_limits<float>::quiet_NaN();
  bad[kHeadScale] = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(IsInRange(bad));
  const MotorVector fixed = ClampToRange(bad);
  EXPECT_TRUE(IsInRange(fixed));
  EXPECT_EQ(fixed[kJawOpen], 1.0f);
  EXPECT_EQ(fixed[kZygomaticMajorL], 0.0f);
  EXPECT_EQ(fixed[kHeadRoll], 0.0f);
  EXPECT_EQ(fixed[kHeadScale], 1.0f);
}

TEST(MotorSetTest, MirrorSwapsSidesAndIsAnInvolution) {
  MotorVector v = NeutralMotorVector();
  v[kZygomaticMajorL] = 0.8f;
  v[kUpperEyelidR] = 0.3f;
  v[kHeadTx] = 0.1f;
  v[kHeadRoll] = 0.2f;
  v[kJawOpen] = 0.5f;
  const MotorVector m = Mirror(v);
  EXPECT_EQ(m[kZygomaticMajorR], 0.8f);
  EXPECT_EQ(m[kZygomaticMajorL], 0.0f);
  EXPECT_EQ(m[kUpperEyelidL], 0.3f);
  EXPECT_EQ(m[kHeadTx], -0.1f);
  EXPECT_EQ(m[kHeadRoll], -0.2f);
  EXPECT_EQ(m[kJawOpen], 0.5f);
  EXPECT_EQ(Mirror(m), v);
}

}  // namespace
}  // namespace mimic
