#include "sender/profile/profile_io.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include <cmath>

#include <gtest/gtest.h>

#include "common/base/file.h"

namespace mimic {
namespace {

std::string TempPath(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("mimic_profile_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

// A decoupled profile with a left-eye and a mouth interpolator fitted on
// made-up examples.
profile::Profile MakeProfile() {
  profile::Profile p = NewProfile();
  p.set_user_name("test");
  p.set_image_width(320);
  p.set_image_height(240);
  p.set_face_width_px(110);
  std::vector<RegionInterpolator> interps;
  for (FaceRegion region : {FaceRegion::kFace, FaceRegion::kLeftEye, FaceRegion::kMouth}) {
    auto* r = p.add_regions();
    r->set_kind(ToRegionKind(region));
    r->mutable_window()->set_width(0.4f);
    r->mutable_window()->set_height(0.3f);
    r->set_match_threshold(0.7f);
    const int views = region == FaceRegion::kMouth ? 3 : 2;
    for (int v = 0; v < views; ++v) {
      auto* view = r->add_views();
      view->set_width(12);
      view->set_height(8);
      for (int i = 0; i < 96; ++i) view->add_mean(static_cast<float>((i * 7 + v * 13) % 255));
    }
    if (region == FaceRegion::kFace) continue;
    RegionInterpolator ri;
    ri.region = region;
    ri.outputs = RegionOutputs(region, Coupling::kDecoupled);
    RowMatrixXf x(views + 1, views), y(views + 1, static_cast<int>(ri.outputs.size()));
    std::mt19937 rng(static_cast<int>(region));
    std::uniform_real_distribution<float> u(0, 1);
    for (int i = 0; i < x.size(); ++i) x.data()[i] = u(rng);
    for (int i = 0; i < y.size(); ++i) y.data()[i] = u(rng);
    ri.rbf = *Rbf::Fit(x, y);
    interps.push_back(std::move(ri));
  }
  StoreMapper(*Mapper::Create(Coupling::kDecoupled, std::move(interps)), &p);
  auto* e = p.add_expressions();
  e->set_name("neutral");
  for (int i = 0; i < kNumControls; ++i) e->add_motor(NeutralMotorVector()[i]);
  return p;
}

PerceptualState SomeInput() {
  PerceptualState in;
  in.x[static_cast<int>(FaceRegion::kLeftEye)] = Eigen::VectorXf::Constant(2, 0.6f);
  in.x[static_cast<int>(FaceRegion::kMouth)] = Eigen::VectorXf::Constant(3, 0.3f);
  in.face_found = true;
  return in;
}

TEST(ProfileIoTest, SavedProfileLoadsAndMapsIdentically) {
  const profile::Profile p = MakeProfile();
  ASSERT_TRUE(ValidateProfile(p).ok()) << ValidateProfile(p).ToString();
  const std::string path = TempPath("roundtrip.mimicprofile");
  ASSERT_TRUE(SaveProfile(p, path).ok());
  auto loaded = LoadProfile(path);
  ASSERT_TRUE(loaded.ok()) << loaded.status().ToString();
  auto a = MapperFromProfile(p);
  auto b = MapperFromProfile(*loaded);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(b->coupling(), Coupling::kDecoupled);
  MotorVector ya, yb;
  ASSERT_TRUE(a->Map(SomeInput(), &ya).ok());
  ASSERT_TRUE(b->Map(SomeInput(), &yb).ok());
  EXPECT_EQ(ya, yb);
  EXPECT_NE(ya[kUpperEyelidL], 0.0f);
}

TEST(ProfileIoTest, SavedProfileKeepsTheLidCoupling) {
  profile::Profile p = MakeProfile();
  p.set_lid_coupling(0.7f);
  const std::string path = TempPath("lids.mimicprofile");
  ASSERT_TRUE(SaveProfile(p, path).ok());
  auto loaded = LoadProfile(path);
  ASSERT_TRUE(loaded.ok()) << loaded.status().ToString();
  EXPECT_FLOAT_EQ(loaded->lid_coupling(), 0.7f);
  // A profile written before the field reads as uncoupled lids.
  EXPECT_EQ(MakeProfile().lid_coupling(), 0.f);
}

TEST(ProfileIoTest, SavedProfileKeepsTheEyeOpenings) {
  profile::Profile p = MakeProfile();
  profile::EyeRange* left = p.mutable_eye_openings()->mutable_left();
  left->set_open(0.36f);
  left->set_half(0.23f);
  left->set_shut(0.10f);
  *p.mutable_eye_openings()->mutable_right() = *left;
  p.mutable_eye_openings()->mutable_right()->set_open(0.33f);
  const std::string path = TempPath("eyes.mimicprofile");
  ASSERT_TRUE(SaveProfile(p, path).ok());
  auto loaded = LoadProfile(path);
  ASSERT_TRUE(loaded.ok()) << loaded.status().ToString();
  ASSERT_TRUE(loaded->has_eye_openings());
  EXPECT_FLOAT_EQ(loaded->eye_openings().left().half(), 0.23f);
  EXPECT_FLOAT_EQ(loaded->eye_openings().right().open(), 0.33f);
  // A profile written before the field has none: the lids come from the views.
  EXPECT_FALSE(MakeProfile().has_eye_openings());
}

profile::TeacherIdentity Identity() {
  profile::TeacherIdentity t;
  for (int i = 0; i < 3 * 68; ++i) t.add_delta_mm(i % 3 == 2 ? 0.f : 0.01f * (i % 50));
  for (int j = 0; j < kNumMuscles; ++j) t.add_field_scale(j == 0 ? 0.8f : 1.f);
  t.set_usual_yaw(0.05f);
  t.set_usual_pitch(-0.1f);
  return t;
}

TEST(ProfileIoTest, SavedProfileKeepsTheTeachersIdentity) {
  profile::Profile p = MakeProfile();
  *p.mutable_teacher_identity() = Identity();
  const std::string path = TempPath("teacher.mimicprofile");
  ASSERT_TRUE(SaveProfile(p, path).ok());
  auto loaded = LoadProfile(path);
  ASSERT_TRUE(loaded.ok()) << loaded.status().ToString();
  ASSERT_TRUE(loaded->has_teacher_identity());
  EXPECT_EQ(loaded->teacher_identity().delta_mm_size(), 3 * 68);
  EXPECT_FLOAT_EQ(loaded->teacher_identity().delta_mm(4), 0.04f);
  EXPECT_FLOAT_EQ(loaded->teacher_identity().field_scale(0), 0.8f);
  EXPECT_FLOAT_EQ(loaded->teacher_identity().usual_pitch(), -0.1f);
  EXPECT_FALSE(MakeProfile().has_teacher_identity());
}

// The observer's rests travel in the profile; a value no face reads is
// refused, naming the field.
TEST(ProfileIoTest, TheObserversRestsRoundTripAndImpossibleOnesAreRefused) {
  profile::Profile p = MakeProfile();
  p.set_mouth_closed(0.02f);
  p.set_mouth_rest_width(0.55f);
  p.set_brow_rest_left(0.24f);
  p.set_brow_rest_right(0.25f);
  auto loaded = ParseProfile(SerializeProfile(p));
  ASSERT_TRUE(loaded.ok()) << loaded.status().ToString();
  EXPECT_FLOAT_EQ(loaded->mouth_rest_width(), 0.55f);
  EXPECT_FLOAT_EQ(loaded->mouth_closed(), 0.02f);
  for (const float bad : {0.0f, -0.5f, 3.0f, std::nanf("")}) {
    p.set_mouth_rest_width(bad);
    auto r = ParseProfile(SerializeProfile(p));
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_EQ(r.status().code(), StatusCode::kCorrupt);
    EXPECT_NE(r.status().message().find("mouth_rest_width"), std::string::npos);
  }
}

TEST(ProfileIoTest, TruncatedProfileIsRefusedAtEveryLength) {
  const std::string bytes = SerializeProfile(MakeProfile());
  for (size_t len = 0; len < bytes.size(); ++len) {
    EXPECT_FALSE(ParseProfile(std::string_view(bytes.data(), len)).ok()) << len;
  }
  EXPECT_TRUE(ParseProfile(bytes).ok());
}

// Issue 16: a profile with a byte flipped in the middle loaded and streamed.
// With the checksum, every byte of the file, each changed every way, is refused.
TEST(ProfileIoTest, AProfileWithAnySingleByteChangedIsRefused) {
  const std::string bytes = SerializeProfile(MakeProfile());
  for (size_t i = 0; i < bytes.size(); ++i) {
    for (int x = 1; x < 256; x += 17) {
      std::string b = bytes;
      b[i] = static_cast<char>(b[i] ^ x);
      auto p = ParseProfile(b);
      ASSERT_FALSE(p.ok()) << "byte " << i << " ^ " << x;
      EXPECT_EQ(p.status().code(), StatusCode::kCorrupt);
    }
  }
}

TEST(ProfileIoTest, AProfileFromBeforeTheChecksumIsRefusedWithAdvice) {
  profile::Profile p = MakeProfile();
  p.set_format_version(1);
  auto r = ParseProfile(p.SerializeAsString());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kUnsupported);
  EXPECT_NE(r.status().message().find("recalibrate"), std::string::npos);
}

TEST(ProfileIoTest, RandomBytesAreNotAProfile) {
  auto p = ParseProfile("this is not a profile at all");
  EXPECT_FALSE(p.ok());
  EXPECT_FALSE(ParseProfile("").ok());
}

TEST(ProfileIoTest, WrongMagicIsRefusedAsCorrupt) {
  profile::Profile p = MakeProfile();
  p.set_magic(0x12345678);
  auto r = ParseProfile(SerializeProfile(p));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kCorrupt);
  EXPECT_NE(r.status().message().find("not a Mimic profile"), std::string::npos);
}

TEST(ProfileIoTest, WrongFormatVersionIsRefusedAsUnsupported) {
  profile::Profile p = MakeProfile();
  p.set_format_version(3);
  auto r = ParseProfile(SerializeProfile(p));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kUnsupported);
  EXPECT_NE(r.status().message().find("format version 3"), std::string::npos);
}

TEST(ProfileIoTest, WrongMuscleSetIsRefusedWithAdvice) {
  profile::Profile p = MakeProfile();
  p.set_muscle_set_id(MotorSetId() ^ 1);
  auto r = ParseProfile(SerializeProfile(p));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kUnsupported);
  EXPECT_NE(r.status().message().find("recalibrate"), std::string::npos);
  p = MakeProfile();
  p.set_muscle_set_version(kMotorSetVersion + 1);
  EXPECT_FALSE(ParseProfile(SerializeProfile(p)).ok());
}

// Each mutation breaks one consistency rule and must be refused with a
// message naming it.
struct Mutation {
  const char* name;
  const char* expect;  // substring of the message
  void (*apply)(profile::Profile*);
};

profile::RegionModel* Mouth(profile::Profile* p) { return p->mutable_regions(2); }

const Mutation kMutations[] = {
    {"view mean size", "mean values",
     [](profile::Profile* p) { Mouth(p)->mutable_views(0)->add_mean(1); }},
    {"view too small", "outside",
     [](profile::Profile* p) { Mouth(p)->mutable_views(1)->set_width(2); }},
    {"view variance size", "variance values",
     [](profile::Profile* p) { Mouth(p)->mutable_views(0)->add_variance(1); }},
    {"nan pixel", "non-finite",
     [](profile::Profile* p) { Mouth(p)->mutable_views(0)->set_mean(3, NAN); }},
    {"input dim", "input_dim",
     [](profile::Profile* p) { Mouth(p)->mutable_interpolator()->set_input_dim(2); }},
    {"centres", "centre values",
     [](profile::Profile* p) { Mouth(p)->mutable_interpolator()->add_centers(0.5f); }},
    {"weights", "weights, expected",
     [](profile::Profile* p) {
       Mouth(p)->mutable_interpolator()->mutable_weights()->RemoveLast();
     }},
    {"output index", "not a face control",
     [](profile::Profile* p) { Mouth(p)->mutable_interpolator()->set_outputs(0, kHeadTx); }},
    {"output twice", "listed twice",
     [](profile::Profile* p) { Mouth(p)->mutable_interpolator()->set_outputs(1, 0); }},
    {"control in two regions", "already driven",
     [](profile::Profile* p) { Mouth(p)->mutable_interpolator()->set_outputs(0, kUpperEyelidL); }},
    {"inf weight", "non-finite",
     [](profile::Profile* p) { Mouth(p)->mutable_interpolator()->set_weights(0, INFINITY); }},
    {"kernel", "unknown kernel",
     [](profile::Profile* p) {
       Mouth(p)->mutable_interpolator()->set_kernel(static_cast<profile::Kernel>(9));
     }},
    {"gaussian width", "kernel width",
     [](profile::Profile* p) {
       Mouth(p)->mutable_interpolator()->set_kernel(profile::KERNEL_GAUSSIAN);
       Mouth(p)->mutable_interpolator()->set_kernel_width(0);
     }},
    {"affine weights", "affine weights",
     [](profile::Profile* p) { Mouth(p)->mutable_interpolator()->set_affine(true); }},
    {"negative ridge", "ridge",
     [](profile::Profile* p) { Mouth(p)->mutable_interpolator()->set_ridge(-1); }},
    {"region twice", "appears twice",
     [](profile::Profile* p) { p->mutable_regions(1)->set_kind(profile::REGION_MOUTH); }},
    {"region kind", "unknown region",
     [](profile::Profile* p) {
       p->mutable_regions(0)->set_kind(static_cast<profile::RegionKind>(42));
     }},
    {"window", "window", [](profile::Profile* p) { Mouth(p)->mutable_window()->set_width(-1); }},
    {"full face coupling", "full-face coupled",
     [](profile::Profile* p) { p->set_decoupled(false); }},
    {"expression size", "motor values",
     [](profile::Profile* p) { p->mutable_expressions(0)->add_motor(0); }},
    {"no regions", "regions", [](profile::Profile* p) { p->clear_regions(); }},
    {"no views", "views", [](profile::Profile* p) { Mouth(p)->clear_views(); }},
    {"lid coupling", "lid coupling", [](profile::Profile* p) { p->set_lid_coupling(1.5f); }},
    {"nan lid coupling", "lid coupling", [](profile::Profile* p) { p->set_lid_coupling(NAN); }},
    {"teacher identity size", "teacher identity",
     [](profile::Profile* p) {
       *p->mutable_teacher_identity() = Identity();
       p->mutable_teacher_identity()->add_field_scale(1.f);
     }},
    {"teacher identity offset", "teacher identity",
     [](profile::Profile* p) {
       *p->mutable_teacher_identity() = Identity();
       p->mutable_teacher_identity()->set_delta_mm(7, 80.f);
     }},
    {"teacher identity share", "teacher identity",
     [](profile::Profile* p) {
       *p->mutable_teacher_identity() = Identity();
       p->mutable_teacher_identity()->set_field_scale(3, NAN);
     }},
    {"eye openings", "eye openings",
     [](profile::Profile* p) {
       p->mutable_eye_openings()->mutable_left()->set_open(0.3f);  // half, shut 0: not below
     }},
    {"eye openings order", "eye openings",
     [](profile::Profile* p) {
       profile::EyeRange* r = p->mutable_eye_openings()->mutable_right();
       r->set_open(0.2f);
       r->set_half(0.25f);
       r->set_shut(0.1f);
       *p->mutable_eye_openings()->mutable_left() = *r;
     }},
    {"targets", "targets",
     [](profile::Profile* p) { Mouth(p)->mutable_interpolator()->add_targets(1); }},
};

TEST(ProfileIoTest, EveryInconsistencyIsRefusedWithAClearMessage) {
  for (const Mutation& m : kMutations) {
    profile::Profile p = MakeProfile();
    m.apply(&p);
    auto r = ParseProfile(SerializeProfile(p));
    ASSERT_FALSE(r.ok()) << m.name;
    EXPECT_NE(r.status().message().find(m.expect), std::string::npos)
        << m.name << ": " << r.status().message();
  }
}

TEST(ProfileIoTest, SaveRefusesAnInvalidProfileAndKeepsTheOldFile) {
  const std::string path = TempPath("keep.mimicprofile");
  ASSERT_TRUE(SaveProfile(MakeProfile(), path).ok());
  profile::Profile bad = MakeProfile();
  bad.set_magic(0);
  EXPECT_FALSE(SaveProfile(bad, path).ok());
  EXPECT_TRUE(LoadProfile(path).ok());
}

TEST(ProfileIoTest, LoadErrorsNameTheFile) {
  const std::string path = TempPath("garbage.mimicprofile");
  ASSERT_TRUE(WriteFileAtomic(path, "\x0a\xff\xff\xff\x0f garbage").ok());
  auto r = LoadProfile(path);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().ToString().find(path), std::string::npos);
  auto missing = LoadProfile(TempPath("does-not-exist"));
  EXPECT_FALSE(missing.ok());
}

TEST(ProfileIoTest, FullFaceProfileBuildsAFullFaceMapper) {
  profile::Profile p = NewProfile();
  auto* r = p.add_regions();
  r->set_kind(profile::REGION_FULL_FACE);
  r->mutable_window()->set_width(1);
  r->mutable_window()->set_height(1.2f);
  for (int v = 0; v < 2; ++v) {
    auto* view = r->add_views();
    view->set_width(8);
    view->set_height(8);
    for (int i = 0; i < 64; ++i) view->add_mean(static_cast<float>(i * (v + 1)));
  }
  RegionInterpolator ri;
  ri.outputs = RegionOutputs(FaceRegion::kFace, Coupling::kFullFace);
  RowMatrixXf x(2, 2), y = RowMatrixXf::Zero(2, kNumMuscles);
  x << 1, 0.2f, 0.2f, 1;
  y(1, kUpperEyelidL) = y(1, kUpperEyelidR) = 1;
  ri.rbf = *Rbf::Fit(x, y);
  StoreMapper(*Mapper::Create(Coupling::kFullFace, {ri}), &p);
  auto m = MapperFromProfile(*ParseProfile(SerializeProfile(p)));
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_EQ(m->coupling(), Coupling::kFullFace);
}

}  // namespace
}  // namespace mimic
