#include "common/face/expressions.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace mimic {
namespace {

TEST(ExpressionsTest, RequiredPresetsExist) {
  for (const char* name : {"neutral", "smile", "surprise", "frown", "jaw_open", "blink_left",
                           "blink_right", "wink", "sad", "angry", "disgust", "pucker"}) {
    EXPECT_TRUE(FindExpression(name).has_value()) << name;
  }
  EXPECT_FALSE(FindExpression("smirk_of_doom").has_value());
  EXPECT_EQ(Expressions().front().name, "neutral");
}

TEST(ExpressionsTest, NamesAreUniqueAndLookupReturnsTheListedVector) {
  std::set<std::string> names;
  for (const auto& e : Expressions()) {
    EXPECT_TRUE(names.insert(std::string(e.name)).second) << e.name;
    EXPECT_FALSE(e.description.empty());
    EXPECT_EQ(*FindExpression(e.name), e.y);
  }
}

TEST(ExpressionsTest, PresetsAreInRangeWithNeutralPose) {
  const MotorVector neutral = NeutralMotorVector();
  for (const auto& e : Expressions()) {
    EXPECT_TRUE(IsInRange(e.y)) << e.name;
    EXPECT_EQ(e.y.tail<kNumPose>(), neutral.tail<kNumPose>()) << e.name;
    if (e.name != "neutral") {
      EXPECT_NE(e.y, neutral) << e.name;
    }
  }
  EXPECT_EQ(*FindExpression("neutral"), neutral);
}

TEST(ExpressionsTest, BlinksAreMirrorImages) {
  EXPECT_EQ(Mirror(*FindExpression("blink_left")), *FindExpression("blink_right"));
  const MotorVector smile = *FindExpression("smile");
  EXPECT_EQ(Mirror(smile), smile);
}

}  // namespace
}  // namespace mimic
