// The appearance value: its bytes round-trip, and every limit refuses an
// appearance that breaks it with one clear Status (the generic face then
// stays); the per-vertex texturing samples the face, never the eyes, the
// teeth or the mouth's inside.
#include "common/appearance/appearance.h"

#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/face/face_geometry.h"
#include "common/face/face_model.h"
#include "proto/mimic/profile.pb.h"

namespace mimic {
namespace {

// A 120x160 picture whose face (the default head, frontal, 1.2 px/mm)
// fills it: the eye centres at (60, 60).
Appearance MakeAppearance() {
  cv::Mat picture(160, 120, CV_8UC3, cv::Scalar(90, 120, 200));
  cv::circle(picture, {60, 80}, 40, cv::Scalar(30, 60, 180), -1);
  Appearance a;
  a.conformation.face_width = 0.9f;
  cv::imencode(".jpg", picture, a.jpeg, {cv::IMWRITE_JPEG_QUALITY, 90});
  a.texture_width = 120;
  a.texture_height = 160;
  a.projection.scale_px_per_mm = 1.2f;
  a.projection.offset_px = {60, 60};
  a.projection.warp_anchor = {{40, 60}, {80, 60}};
  a.projection.warp_offset = {{1, 0}, {-1, 0}};
  a.projection.outline = {{5, 5}, {115, 5}, {115, 155}, {5, 155}};
  a.source_frame = 42;
  return a;
}

TEST(AppearanceTest, BytesRoundTrip) {
  const Appearance a = MakeAppearance();
  const std::string bytes = SerializeAppearance(a);
  EXPECT_LE(bytes.size(), kAppearanceMaxBytes);
  StatusOr<Appearance> b = ParseAppearance(bytes);
  ASSERT_TRUE(b.ok()) << b.status().ToString();
  EXPECT_EQ(b->jpeg, a.jpeg);
  EXPECT_FLOAT_EQ(b->conformation.face_width, 0.9f);
  EXPECT_FLOAT_EQ(b->projection.scale_px_per_mm, 1.2f);
  ASSERT_EQ(b->projection.warp_anchor.size(), 2u);
  EXPECT_FLOAT_EQ(b->projection.warp_offset[1].x(), -1.0f);
  EXPECT_EQ(b->projection.outline.size(), 4u);
  EXPECT_EQ(b->source_frame, 42);
  StatusOr<RgbImage> t = DecodeTexture(*b);
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  EXPECT_EQ(t->width, 120);
  EXPECT_EQ(t->height, 160);
}

TEST(AppearanceTest, EveryShapeParameterRoundTrips) {
  Appearance a = MakeAppearance();
  for (int j = 0; j < kNumConformationParams; ++j) {
    a.conformation.*kConformationParams[j] = 0.81f + 0.035f * j;
  }
  StatusOr<Appearance> b = ParseAppearance(SerializeAppearance(a));
  ASSERT_TRUE(b.ok()) << b.status().ToString();
  for (int j = 0; j < kNumConformationParams; ++j) {
    EXPECT_FLOAT_EQ(b->conformation.*kConformationParams[j], 0.81f + 0.035f * j)
        << kConformationParamNames[j];
  }
}

// Appearances saved before face height, jaw width and nose width (and
// later eye size, lip thickness and brow height) were in the builder have
// no such fields: their heads keep the default there.
TEST(AppearanceTest, AnOlderAppearanceKeepsTheDefaultForTheLaterParameters) {
  profile::Appearance p;
  Appearance a = MakeAppearance();
  a.conformation.eye_size = a.conformation.lip_thickness = a.conformation.brow_height = 0.85f;
  ToProto(a, &p);
  p.mutable_conformation()->clear_face_height();
  p.mutable_conformation()->clear_jaw_width();
  p.mutable_conformation()->clear_nose_width();
  p.mutable_conformation()->clear_eye_size();
  p.mutable_conformation()->clear_lip_thickness();
  p.mutable_conformation()->clear_brow_height();
  StatusOr<Appearance> b = ParseAppearance(p.SerializeAsString());
  ASSERT_TRUE(b.ok()) << b.status().ToString();
  EXPECT_FLOAT_EQ(b->conformation.face_height, 1.0f);
  EXPECT_FLOAT_EQ(b->conformation.jaw_width, 1.0f);
  EXPECT_FLOAT_EQ(b->conformation.nose_width, 1.0f);
  EXPECT_FLOAT_EQ(b->conformation.eye_size, 1.0f);
  EXPECT_FLOAT_EQ(b->conformation.lip_thickness, 1.0f);
  EXPECT_FLOAT_EQ(b->conformation.brow_height, 1.0f);
  EXPECT_FLOAT_EQ(b->conformation.face_width, 0.9f);
}

TEST(AppearanceTest, AnOversizedTextureIsRefused) {
  Appearance a = MakeAppearance();
  a.jpeg.resize(kAppearanceMaxJpegBytes + 1, 0);
  const Status s = ValidateAppearance(a);
  EXPECT_EQ(s.code(), StatusCode::kCorrupt);
  EXPECT_NE(s.message().find("over the limit"), std::string::npos) << s.message();
  profile::Appearance p;
  ToProto(a, &p);
  EXPECT_EQ(FromProto(p).status().code(), StatusCode::kCorrupt);
}

TEST(AppearanceTest, OversizedBytesAreRefusedBeforeParsing) {
  const std::string bytes(kAppearanceMaxBytes + 1, '\0');
  const Status s = ParseAppearance(bytes).status();
  EXPECT_EQ(s.code(), StatusCode::kCorrupt);
  EXPECT_NE(s.message().find("over the limit"), std::string::npos) << s.message();
}

TEST(AppearanceTest, AJpegThatDoesNotDecodeIsRefused) {
  Appearance a = MakeAppearance();
  for (size_t i = 0; i < a.jpeg.size(); ++i) a.jpeg[i] = static_cast<uint8_t>(i * 37);
  EXPECT_TRUE(ValidateAppearance(a).ok());
  const Status s = DecodeTexture(a).status();
  EXPECT_EQ(s.code(), StatusCode::kCorrupt);
  EXPECT_EQ(MakeFaceTexture(a, FaceModel().rest_mesh()).status().code(), StatusCode::kCorrupt);
}

TEST(AppearanceTest, ATextureOfAnotherSizeThanStatedIsRefused) {
  Appearance a = MakeAppearance();
  a.texture_width = 100;
  const Status s = DecodeTexture(a).status();
  EXPECT_EQ(s.code(), StatusCode::kCorrupt);
  EXPECT_NE(s.message().find("stated"), std::string::npos) << s.message();
}

TEST(AppearanceTest, OutOfRangeValuesAreRefused) {
  const auto refused = [](auto change) {
    Appearance a = MakeAppearance();
    change(a);
    return ValidateAppearance(a).code() == StatusCode::kCorrupt;
  };
  EXPECT_TRUE(refused([](Appearance& a) { a.conformation.jaw_size = 1.3f; }));
  EXPECT_TRUE(refused([](Appearance& a) { a.conformation.jaw_width = 0.7f; }));
  EXPECT_TRUE(refused([](Appearance& a) { a.conformation.face_height = NAN; }));
  EXPECT_TRUE(refused([](Appearance& a) { a.conformation.eye_size = 1.25f; }));
  EXPECT_TRUE(refused([](Appearance& a) { a.conformation.brow_height = 0.75f; }));
  EXPECT_TRUE(refused([](Appearance& a) { a.conformation.eye_spacing = NAN; }));
  EXPECT_TRUE(refused([](Appearance& a) { a.projection.yaw = 1.5f; }));
  EXPECT_TRUE(refused([](Appearance& a) { a.projection.scale_px_per_mm = 0; }));
  EXPECT_TRUE(refused([](Appearance& a) { a.projection.offset_px.x() = INFINITY; }));
  EXPECT_TRUE(refused([](Appearance& a) { a.projection.warp_offset[0] = {100, 0}; }));
  EXPECT_TRUE(refused([](Appearance& a) { a.projection.warp_offset.pop_back(); }));
  EXPECT_TRUE(refused([](Appearance& a) { a.projection.outline.resize(2); }));
  EXPECT_TRUE(refused([](Appearance& a) { a.texture_height = 4096; }));
  EXPECT_TRUE(refused([](Appearance& a) { a.jpeg.clear(); }));
}

TEST(AppearanceTest, EveryTruncationIsRefusedOrValid) {
  const std::string bytes = SerializeAppearance(MakeAppearance());
  for (size_t n = 0; n < bytes.size(); n += 7) {
    StatusOr<Appearance> a = ParseAppearance(bytes.substr(0, n));
    if (a.ok()) {
      EXPECT_TRUE(ValidateAppearance(*a).ok());
    }
  }
}

TEST(AppearanceTest, TheFaceIsTexturedAndTheEyesAndTeethAreNot) {
  const Appearance a = MakeAppearance();
  FaceModel model(a.conformation);
  const FaceMesh& rest = model.rest_mesh();
  StatusOr<FaceTexture> t = MakeFaceTexture(a, rest);
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  ASSERT_EQ(t->uvw.size(), rest.vertex_count());
  int textured_skin = 0;
  for (size_t i = 0; i < rest.vertex_count(); ++i) {
    const Material m = rest.materials[i];
    if (m == Material::kSclera || m == Material::kIris || m == Material::kPupil ||
        m == Material::kTeeth || m == Material::kMouthInterior) {
      EXPECT_EQ(t->uvw[i].z(), 0.0f) << "vertex " << i;
    }
    // The back of the head faces away from the camera.
    if (rest.positions[i].z() < -60) {
      EXPECT_EQ(t->uvw[i].z(), 0.0f) << "vertex " << i;
    }
    if (m == Material::kSkin && t->uvw[i].z() > 0.99f) ++textured_skin;
  }
  EXPECT_GT(textured_skin, 500);
  // The eye centre's neighbourhood samples where the projection puts it.
  const Eigen::Vector2f u = ProjectToTexture(a.projection, Eigen::Vector3f(0, -30, 40));
  EXPECT_NEAR(u.x(), 60.0f, 1.0f);
  EXPECT_NEAR(u.y(), 60.0f + 1.2f * 30.0f, 1.0f);
  // The skin colour comes from the picture's face (B 30, G 60, R 180).
  EXPECT_GT(t->skin.r, t->skin.b + 60);
}

// Each eye is one part of the personalised head: the warp's offsets move
// its eyeball by the offset at the eye's centre and its lids by that
// offset's height and depth (across, each its own: the fissure's ends go to
// the person's corners), so where the person's fissure is taller or shorter
// than the model's the shut lids still meet over the eyeball.
TEST(AppearanceTest, TheEyeballAndLidsMoveTogetherAndTheShutLidsMeet) {
  Appearance a = MakeAppearance();
  // The left eye's centre (31.5 mm, 0) lands at (97.8, 60) px; the warp
  // pulls the upper lid's margin 3 px up and the lower's 3 px down, both 2 px out.
  a.projection.warp_anchor = {{98, 54}, {98, 66}, {40, 60}};
  a.projection.warp_offset = {{2, -3}, {2, 3}, {0, 0}};
  FaceModel model(a.conformation);
  const FaceGeometry& g = model.geometry();
  StatusOr<FaceTexture> t = MakeFaceTexture(a, model.rest_mesh());
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  // The eyeball's vertices take one offset; near the left eye's middle
  // column the lids' kinematic vertices take its height and depth.
  const float ex = g.landmarks.eye_x;
  Eigen::Vector3f eyeball_offset = Eigen::Vector3f::Constant(NAN);
  int lid_vertices = 0;
  for (size_t v = 0; v < g.mesh.vertex_count(); ++v) {
    const Eigen::Vector3f& p = g.mesh.positions[v];
    const Material m = g.mesh.materials[v];
    if (p.x() > 0 && (m == Material::kSclera || m == Material::kIris || m == Material::kPupil)) {
      if (std::isnan(eyeball_offset.x())) eyeball_offset = t->offset[v];
      EXPECT_LT((t->offset[v] - eyeball_offset).norm(), 1e-4f) << "eyeball vertex " << v;
    }
  }
  ASSERT_FALSE(std::isnan(eyeball_offset.x()));
  EXPECT_GT(eyeball_offset.norm(), 0.0f);
  for (size_t v = 0; v < g.mesh.vertex_count(); ++v) {
    const Eigen::Vector3f& p = g.mesh.positions[v];
    if (g.eye_of[v] != 0 || std::abs(p.x() - ex) > 8.f) continue;
    if (g.attachment[v] != Attachment::kUpperLid && g.attachment[v] != Attachment::kLowerLid)
      continue;
    EXPECT_NEAR(t->offset[v].y(), eyeball_offset.y(), 1e-4f) << "lid vertex " << v;
    EXPECT_NEAR(t->offset[v].z(), eyeball_offset.z(), 1e-4f) << "lid vertex " << v;
    ++lid_vertices;
  }
  EXPECT_GT(lid_vertices, 10);
  // The warp itself stretches the eye: it samples the margins more than
  // 3 px further apart than the projection alone.
  const Eigen::Vector3f up(ex, 4.5f, 12.f), lo(ex, -4.5f, 12.f);
  const float stretch =
      (ProjectToTexture(a.projection, lo) - ProjectToTexture(a.projection, up)).y() - 1.2f * 9.0f;
  EXPECT_GT(stretch, 3.0f);
  // Shut, drawn with the offsets: the upper lid's margin meets the lower's.
  MotorVector y = NeutralMotorVector();
  y[kUpperEyelidL] = 1.f;
  model.Settle(y);
  float top = -1e9f, bottom = 1e9f;  // the lower lid's highest, the upper's lowest
  for (size_t v = 0; v < g.mesh.vertex_count(); ++v) {
    if (g.eye_of[v] != 0) continue;
    const Eigen::Vector3f p = model.mesh().positions[v] + t->offset[v];
    if (std::abs(p.x() - ex - t->offset[v].x()) > 1.5f) continue;
    if (g.attachment[v] == Attachment::kUpperLid) bottom = std::min(bottom, p.y());
    if (g.attachment[v] == Attachment::kLowerLid) top = std::max(top, p.y());
  }
  EXPECT_NEAR(bottom - top, 0.0f, 0.3f);
}

}  // namespace
}  // namespace mimic
