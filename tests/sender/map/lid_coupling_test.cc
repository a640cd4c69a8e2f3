#include "sender/map/lid_coupling.h"

#include <cmath>

#include <gtest/gtest.h>

namespace mimic {
namespace {

std::vector<MotorVector> Lids(float wink_share) {
  // 40 frames: a blink every 10, both lids; with wink_share > 0 the right
  // lid also closes alone that often.
  std::vector<MotorVector> out;
  for (int i = 0; i < 40; ++i) {
    MotorVector y = NeutralMotorVector();
    const float blink = (i % 10 < 2) ? 0.9f : 0.05f;
    y[kUpperEyelidL] = blink;
    y[kUpperEyelidR] = (wink_share > 0 && i % 10 == 5) ? 0.9f : blink;
    out.push_back(y);
  }
  return out;
}

TEST(LidCouplingTest, LidsThatCloseTogetherAreCoupled) {
  EXPECT_FLOAT_EQ(LidCoupling::FromLabels(Lids(0)).pull(), LidCoupling::kPull);
}

TEST(LidCouplingTest, APersonWhoWinksIsLeftAlone) {
  EXPECT_FLOAT_EQ(LidCoupling::FromLabels(Lids(1)).pull(), 0.0f);
}

TEST(LidCouplingTest, TooFewOrStillLabelsCoupleNothing) {
  std::vector<MotorVector> few = Lids(0);
  few.resize(LidCoupling::kMinFrames - 1);
  EXPECT_FLOAT_EQ(LidCoupling::FromLabels(few).pull(), 0.0f);
  EXPECT_FLOAT_EQ(LidCoupling::FromLabels(std::vector<MotorVector>(50, NeutralMotorVector())).pull(),
                  0.0f);
}

TEST(LidCouplingTest, AOneEyedBlinkBecomesABlinkWithTheSameMean) {
  MotorVector y = NeutralMotorVector();
  y[kUpperEyelidL] = 0.1f;
  y[kUpperEyelidR] = 0.9f;
  LidCoupling(0.7f).Apply(&y);
  EXPECT_NEAR(y[kUpperEyelidL] + y[kUpperEyelidR], 1.0f, 1e-6);
  EXPECT_NEAR(y[kUpperEyelidL], 0.38f, 1e-6);
  EXPECT_NEAR(y[kUpperEyelidR], 0.62f, 1e-6);
  MotorVector z = y;
  LidCoupling().Apply(&z);
  EXPECT_EQ(z, y);
}

}  // namespace
}  // namespace mimic
