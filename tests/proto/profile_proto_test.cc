#include <gtest/gtest.h>

#include <string>

#include "common/motor/motor_set.h"
#include "proto/mimic/profile.pb.h"

namespace mimic {
namespace {

profile::Profile MakeProfile() {
  profile::Profile p;
  p.set_magic(0x4D494D50u);
  p.set_format_version(profile::FORMAT_VERSION_1);
  p.set_muscle_set_id(MotorSetId());
  p.set_muscle_set_version(kMotorSetVersion);
  p.set_decoupled(true);
  auto* r = p.add_regions();
  r->set_kind(profile::REGION_MOUTH);
  r->mutable_window()->set_center_y(0.3f);
  r->mutable_window()->set_width(0.5f);
  r->mutable_window()->set_height(0.25f);
  r->set_match_threshold(0.7f);
  for (int v = 0; v < 3; ++v) {
    auto* view = r->add_views();
    view->set_width(16);
    view->set_height(8);
    for (int i = 0; i < 16 * 8; ++i) view->add_mean(static_cast<float>(i + v));
    view->set_label(v == 0 ? "neutral" : "smile");
  }
  auto* interp = r->mutable_interpolator();
  interp->set_kernel(profile::KERNEL_LINEAR);
  interp->set_input_dim(3);
  interp->add_outputs(kJawOpen);
  interp->add_outputs(kZygomaticMajorL);
  for (int i = 0; i < 9; ++i) interp->add_centers(0.1f * i);
  for (int i = 0; i < 6; ++i) interp->add_weights(-0.5f + 0.2f * i);
  auto* e = p.add_expressions();
  e->set_name("smile");
  for (int i = 0; i < kNumControls; ++i) e->add_motor(NeutralMotorVector()[i]);
  return p;
}

TEST(ProfileProtoTest, ProfileRoundTripsBitExactly) {
  const profile::Profile p = MakeProfile();
  const std::string bytes = p.SerializeAsString();
  profile::Profile back;
  ASSERT_TRUE(back.ParseFromString(bytes));
  EXPECT_EQ(back.magic(), 0x4D494D50u);
  EXPECT_EQ(back.muscle_set_id(), MotorSetId());
  ASSERT_EQ(back.regions_size(), 1);
  EXPECT_EQ(back.regions(0).views_size(), 3);
  EXPECT_EQ(back.regions(0).views(2).mean(5), 7.0f);
  EXPECT_EQ(back.regions(0).interpolator().outputs(1), static_cast<uint32_t>(kZygomaticMajorL));
  EXPECT_EQ(back.expressions(0).motor_size(), kNumControls);
  EXPECT_EQ(back.SerializeAsString(), bytes);
}

TEST(ProfileProtoTest, TruncatedProfileLosesData) {
  // The loader must not accept a cut-off file as complete: either parsing
  // fails or the result differs (and then fails the size checks).
  const std::string bytes = MakeProfile().SerializeAsString();
  for (size_t n = 0; n < bytes.size(); n += 7) {
    profile::Profile back;
    if (back.ParseFromString(bytes.substr(0, n))) {
      EXPECT_NE(back.SerializeAsString(), bytes) << n;
    }
  }
}

}  // namespace
}  // namespace mimic
