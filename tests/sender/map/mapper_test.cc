#include "sender/map/mapper.h"

#include <gtest/gtest.h>

namespace mimic {
namespace {

Eigen::VectorXf Vec(std::initializer_list<float> v) {
  Eigen::VectorXf out(static_cast<int>(v.size()));
  int i = 0;
  for (float f : v) out(i++) = f;
  return out;
}

TEST(RegionOutputsTest, DecoupledRegionsPartitionTheFaceControls) {
  std::array<int, kNumMuscles> hits{};
  for (int r = 0; r < kNumFaceRegions; ++r) {
    for (int o : RegionOutputs(static_cast<FaceRegion>(r), Coupling::kDecoupled)) ++hits[o];
  }
  for (int i = 0; i < kNumMuscles; ++i) EXPECT_EQ(hits[i], 1) << Info(i).name;
  EXPECT_TRUE(RegionOutputs(FaceRegion::kFace, Coupling::kDecoupled).empty());
}

TEST(RegionOutputsTest, EyesDriveLidAndOrbicularisOfTheirSide) {
  EXPECT_EQ(RegionOutputs(FaceRegion::kLeftEye, Coupling::kDecoupled),
            (std::vector<int>{kOrbicularisOculiL, kUpperEyelidL}));
  EXPECT_EQ(RegionOutputs(FaceRegion::kRightEye, Coupling::kDecoupled),
            (std::vector<int>{kOrbicularisOculiR, kUpperEyelidR}));
  EXPECT_EQ(RegionOutputs(FaceRegion::kLeftBrow, Coupling::kDecoupled),
            (std::vector<int>{kFrontalisInnerL, kFrontalisOuterL, kCorrugatorL}));
  const auto mouth = RegionOutputs(FaceRegion::kMouth, Coupling::kDecoupled);
  EXPECT_EQ(mouth.front(), kJawOpen);
  EXPECT_EQ(mouth.size(), 14u);
}

TEST(RegionOutputsTest, FullFaceDrivesEverything) {
  EXPECT_EQ(RegionOutputs(FaceRegion::kFace, Coupling::kFullFace).size(),
            static_cast<size_t>(kNumMuscles));
  EXPECT_TRUE(RegionOutputs(FaceRegion::kMouth, Coupling::kFullFace).empty());
}

RegionInterpolator EyeInterpolator(FaceRegion region) {
  // Two views (open, closed); X = their scores.
  RowMatrixXf x(2, 2), y(2, 2);
  x << 1.0f, 0.4f, 0.4f, 1.0f;
  y << 0, 0, 0.3f, 1;  // (orbicularis_oculi, upper_eyelid)
  RegionInterpolator r;
  r.region = region;
  r.outputs = RegionOutputs(region, Coupling::kDecoupled);
  r.rbf = *Rbf::Fit(x, y);
  return r;
}

TEST(MapperTest, DecoupledEyesMoveIndependently) {
  auto mapper = Mapper::Create(Coupling::kDecoupled, {EyeInterpolator(FaceRegion::kLeftEye),
                                                      EyeInterpolator(FaceRegion::kRightEye)});
  ASSERT_TRUE(mapper.ok()) << mapper.status().ToString();
  PerceptualState in;
  in.x[static_cast<int>(FaceRegion::kLeftEye)] = Vec({0.4f, 1.0f});
  in.x[static_cast<int>(FaceRegion::kRightEye)] = Vec({1.0f, 0.4f});
  in.face_found = true;
  in.image_width = 320;
  in.image_height = 240;
  in.face = {192.0f, 108.0f, 1.1f, 0.02f};  // 32 px right of and 12 px above the centre
  MotorVector y;
  ASSERT_TRUE(mapper->Map(in, &y).ok());
  EXPECT_NEAR(y[kUpperEyelidL], 1.0f, 1e-5f);
  EXPECT_NEAR(y[kUpperEyelidR], 0.0f, 1e-5f);
  EXPECT_NEAR(y[kOrbicularisOculiL], 0.3f, 1e-5f);
  EXPECT_EQ(y[kJawOpen], 0.0f);  // no mouth interpolator: neutral
  EXPECT_FLOAT_EQ(y[kHeadTx], 0.1f);
  EXPECT_FLOAT_EQ(y[kHeadTy], -0.05f);
  EXPECT_FLOAT_EQ(y[kHeadScale], 1.1f);
  EXPECT_FLOAT_EQ(y[kHeadRoll], 0.02f);
  EXPECT_FLOAT_EQ(y[kHeadYaw], 0.0f);
}

TEST(MapperTest, OutputsAreClampedToRange) {
  auto mapper = Mapper::Create(Coupling::kDecoupled, {EyeInterpolator(FaceRegion::kLeftEye)});
  ASSERT_TRUE(mapper.ok());
  PerceptualState in;
  // Far outside the examples: the linear ramp extrapolates past [0, 1].
  in.x[static_cast<int>(FaceRegion::kLeftEye)] = Vec({-3.0f, 5.0f});
  in.face_found = true;
  in.face.scale = 9;
  MotorVector y;
  ASSERT_TRUE(mapper->Map(in, &y).ok());
  EXPECT_TRUE(IsInRange(y));
}

TEST(MapperTest, WrongNumberOfScoresIsRefused) {
  auto mapper = Mapper::Create(Coupling::kDecoupled, {EyeInterpolator(FaceRegion::kLeftEye)});
  ASSERT_TRUE(mapper.ok());
  PerceptualState in;
  in.x[static_cast<int>(FaceRegion::kLeftEye)] = Vec({1, 0, 0});
  in.face_found = true;
  MotorVector y;
  const Status s = mapper->Map(in, &y);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("left_eye"), std::string::npos);
}

TEST(MapperTest, InconsistentWiringIsRefused) {
  // The same region twice.
  EXPECT_FALSE(Mapper::Create(Coupling::kDecoupled, {EyeInterpolator(FaceRegion::kLeftEye),
                                                     EyeInterpolator(FaceRegion::kLeftEye)})
                   .ok());
  // Two regions driving one control.
  auto a = EyeInterpolator(FaceRegion::kLeftEye);
  auto b = EyeInterpolator(FaceRegion::kRightEye);
  b.outputs = a.outputs;
  EXPECT_FALSE(Mapper::Create(Coupling::kDecoupled, {a, b}).ok());
  // An output index outside the face controls.
  auto c = EyeInterpolator(FaceRegion::kLeftEye);
  c.outputs[1] = kHeadTx;
  EXPECT_FALSE(Mapper::Create(Coupling::kDecoupled, {c}).ok());
  // Output count differs from the interpolator's.
  auto d = EyeInterpolator(FaceRegion::kLeftEye);
  d.outputs.pop_back();
  EXPECT_FALSE(Mapper::Create(Coupling::kDecoupled, {d}).ok());
  // Full coupling with a regional interpolator.
  EXPECT_FALSE(Mapper::Create(Coupling::kFullFace, {EyeInterpolator(FaceRegion::kLeftEye)}).ok());
  // Unfitted.
  RegionInterpolator e;
  e.region = FaceRegion::kMouth;
  EXPECT_FALSE(Mapper::Create(Coupling::kDecoupled, {e}).ok());
}

TEST(MapperTest, NonFiniteScoresLeaveTheRegionNeutral) {
  auto mapper = Mapper::Create(Coupling::kDecoupled, {EyeInterpolator(FaceRegion::kLeftEye)});
  ASSERT_TRUE(mapper.ok());
  PerceptualState in;
  in.x[static_cast<int>(FaceRegion::kLeftEye)] = Vec({NAN, 1.0f});
  in.face_found = true;
  MotorVector y;
  ASSERT_TRUE(mapper->Map(in, &y).ok());
  EXPECT_EQ(y[kUpperEyelidL], 0.0f);
  EXPECT_TRUE(IsInRange(y));
}

TEST(MapperTest, LostFaceLeavesTheOutputUntouched) {
  auto mapper = Mapper::Create(Coupling::kDecoupled, {EyeInterpolator(FaceRegion::kLeftEye)});
  ASSERT_TRUE(mapper.ok());
  PerceptualState in;
  in.x[static_cast<int>(FaceRegion::kLeftEye)] = Vec({0.4f, 1.0f});
  in.face_found = false;
  MotorVector y = MotorVector::Constant(0.5f);
  EXPECT_EQ(mapper->Map(in, &y).code(), StatusCode::kUnavailable);
  EXPECT_EQ(y, MotorVector::Constant(0.5f));
  // The scores alone still map (calibration uses this).
  ASSERT_TRUE(mapper->MapScores(in.x, &y).ok());
  EXPECT_NEAR(y[kUpperEyelidL], 1.0f, 1e-5f);
}

}  // namespace
}  // namespace mimic

namespace mimic {
namespace {

// The full face's views read head yaw and pitch (what the tracker's face
// transform cannot measure); roll and position stay the tracker's.
TEST(MapperTest, TheFullFaceMayDriveHeadYawAndPitchButNotTheTrackedPose) {
  RowMatrixXf x(2, 2), y(2, 2);
  x << 1.0f, 0.5f, 0.5f, 1.0f;  // a frontal view and a turned one
  y << 0.0f, 0.0f, 0.3f, -0.1f;  // (yaw, pitch)
  RegionInterpolator face;
  face.region = FaceRegion::kFace;
  face.outputs = {kHeadYaw, kHeadPitch};
  face.rbf = *Rbf::Fit(x, y);
  auto mapper = Mapper::Create(Coupling::kDecoupled, {face});
  ASSERT_TRUE(mapper.ok()) << mapper.status().ToString();
  PerceptualState in;
  in.x[static_cast<int>(FaceRegion::kFace)] = Vec({0.5f, 1.0f});
  in.face_found = true;
  in.face = {160.0f, 120.0f, 1.0f, 0.05f};
  MotorVector out;
  ASSERT_TRUE(mapper->Map(in, &out).ok());
  EXPECT_NEAR(out[kHeadYaw], 0.3f, 1e-5f);
  EXPECT_NEAR(out[kHeadPitch], -0.1f, 1e-5f);
  EXPECT_FLOAT_EQ(out[kHeadRoll], 0.05f);

  face.outputs = {kHeadRoll, kHeadPitch};
  EXPECT_FALSE(Mapper::Create(Coupling::kDecoupled, {face}).ok());
}

}  // namespace
}  // namespace mimic
