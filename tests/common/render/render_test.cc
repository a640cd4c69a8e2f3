// The renderer under a real GL context (Mesa llvmpipe under Xvfb): frames are
// not blank, each material shows where the camera math says it must, the
// pose moves the head, per-frame uploads change only what moved.
#include "common/render/face_renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "common/render/materials.h"
#include "common/render/png.h"
#include "tests/common/render/test_mesh.h"

namespace mimic {
namespace {

using testing::MakeTestHead;
using testing::TestHead;

std::unique_ptr<FaceRenderer> MakeRenderer(int w = 320, int h = 240) {
  RenderOptions options;
  options.width = w;
  options.height = h;
  auto r = FaceRenderer::Create(options);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  if (!r.ok()) return nullptr;
  return std::move(r).value();
}

// With MIMIC_TEST_DUMP_DIR set, every frame is also written there as a PNG
// for a person to look at.
void MaybeDump(const RgbImage& image) {
  static int count = 0;
  const char* dir = std::getenv("MIMIC_TEST_DUMP_DIR");
  if (dir == nullptr || image.empty()) return;
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string path = std::string(dir) + "/" + info->name() + "_" +
                           std::to_string(count++) + ".png";
  EXPECT_TRUE(WritePng(path, image).ok());
}

RgbImage RenderOnce(FaceRenderer* r, const FaceMesh& mesh, const MotorVector& y) {
  const Status s = r->Render(mesh, y);
  EXPECT_TRUE(s.ok()) << s.ToString();
  auto image = r->ReadImage();
  EXPECT_TRUE(image.ok()) << image.status().ToString();
  if (!image.ok()) return RgbImage();
  MaybeDump(*image);
  return *image;
}

float Luma(Rgb c) { return 0.299f * c.r + 0.587f * c.g + 0.114f * c.b; }

Rgb PixelAt(const RgbImage& image, const Eigen::Vector2f& p) {
  return image.at(static_cast<int>(p.x()), static_cast<int>(p.y()));
}

bool IsSkinLike(Rgb c) { return c.r > c.g + 15 && c.g > c.b && c.r > 120; }

// Sum of absolute channel differences inside a box around `centre`.
double BoxDifference(const RgbImage& a, const RgbImage& b, const Eigen::Vector2f& centre,
                     int half) {
  double sum = 0;
  for (int y = static_cast<int>(centre.y()) - half; y <= static_cast<int>(centre.y()) + half; ++y) {
    for (int x = static_cast<int>(centre.x()) - half; x <= static_cast<int>(centre.x()) + half;
         ++x) {
      if (x < 0 || y < 0 || x >= a.width || y >= a.height) continue;
      const Rgb p = a.at(x, y), q = b.at(x, y);
      sum += std::abs(p.r - q.r) + std::abs(p.g - q.g) + std::abs(p.b - q.b);
    }
  }
  return sum;
}

TEST(FaceRendererTest, HeadlessFrameIsNotBlankAndShowsSkinOnBackground) {
  auto r = MakeRenderer();
  ASSERT_NE(r, nullptr);
  const TestHead head = MakeTestHead();
  const RgbImage image = RenderOnce(r.get(), head.mesh, NeutralMotorVector());
  ASSERT_EQ(image.width, 320);
  ASSERT_EQ(image.height, 240);
  double sum = 0, sum2 = 0;
  int skin = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const float l = Luma(image.at(x, y));
      sum += l;
      sum2 += l * l;
      skin += IsSkinLike(image.at(x, y));
    }
  }
  const double n = image.width * image.height;
  const double variance = sum2 / n - (sum / n) * (sum / n);
  EXPECT_GT(variance, 200.0);
  EXPECT_GT(skin, n * 0.10) << "too few skin-coloured pixels";
  EXPECT_EQ(image.at(0, 0), kBackground);
  EXPECT_EQ(image.at(image.width - 1, image.height - 1), kBackground);
}

TEST(FaceRendererTest, MaterialsAppearWhereTheCameraProjectsThem) {
  auto r = MakeRenderer();
  ASSERT_NE(r, nullptr);
  const TestHead head = MakeTestHead();
  const MotorVector y = NeutralMotorVector();
  const RgbImage image = RenderOnce(r.get(), head.mesh, y);
  const ViewTransform view = r->View(y);
  const Rgb pupil = PixelAt(image, ProjectToPixel(view, head.left_pupil));
  const Rgb sclera = PixelAt(image, ProjectToPixel(view, head.left_sclera));
  const Rgb mouth = PixelAt(image, ProjectToPixel(view, head.mouth_centre));
  const Rgb lip = PixelAt(image, ProjectToPixel(view, head.upper_lip));
  const Rgb cheek = PixelAt(image, ProjectToPixel(view, head.cheek));
  EXPECT_LT(Luma(pupil), 40) << "pupil";
  EXPECT_GT(Luma(sclera), 150) << "sclera";
  EXPECT_LT(Luma(mouth), 70) << "mouth interior";
  EXPECT_GT(lip.r, lip.g + 50) << "lips are red";
  EXPECT_TRUE(IsSkinLike(cheek)) << int(cheek.r) << "," << int(cheek.g) << "," << int(cheek.b);
  // The subject's left eye is on the viewer's right.
  EXPECT_GT(ProjectToPixel(view, head.left_pupil).x(), image.width / 2.0f);
}

TEST(FaceRendererTest, HeadPoseMovesTheHeadWhereTheCameraPredicts) {
  auto r = MakeRenderer();
  ASSERT_NE(r, nullptr);
  const TestHead head = MakeTestHead();
  MotorVector y = NeutralMotorVector();
  y[kHeadTx] = 0.12f;
  y[kHeadTy] = -0.05f;
  y[kHeadRoll] = 0.3f;
  y[kHeadYaw] = 0.2f;
  y[kHeadScale] = 0.8f;
  const RgbImage moved = RenderOnce(r.get(), head.mesh, y);
  const ViewTransform view = r->View(y);
  const Eigen::Vector2f pupil = ProjectToPixel(view, head.left_pupil);
  const Eigen::Vector2f neutral_pupil =
      ProjectToPixel(r->View(NeutralMotorVector()), head.left_pupil);
  ASSERT_GT((pupil - neutral_pupil).norm(), 15.0f) << "the pose must move the eye visibly";
  // The eye's front (pupil or blue iris) is where the camera says, and the
  // place it left shows skin or background.
  const Rgb now = PixelAt(moved, pupil), left_behind = PixelAt(moved, neutral_pupil);
  EXPECT_TRUE(Luma(now) < 40 || now.b > now.r) << int(now.r) << "," << int(now.g) << "," << int(now.b);
  EXPECT_TRUE(IsSkinLike(left_behind) || left_behind == kBackground) << "the eye left its place";
}

TEST(FaceRendererTest, DeformingPartOfTheMeshChangesOnlyThatPartOfTheFrame) {
  auto r = MakeRenderer();
  ASSERT_NE(r, nullptr);
  TestHead head = MakeTestHead();
  const MotorVector y = NeutralMotorVector();
  const RgbImage before = RenderOnce(r.get(), head.mesh, y);
  // Open the "mouth": push the lip ellipsoid's lower half down by 8 mm.
  for (size_t i = head.lips_begin; i < head.lips_end; ++i) {
    if (head.mesh.positions[i].y() < head.mouth_centre.y()) head.mesh.positions[i].y() -= 8;
  }
  const RgbImage after = RenderOnce(r.get(), head.mesh, y);
  const ViewTransform view = r->View(y);
  const Eigen::Vector2f mouth = ProjectToPixel(view, head.mouth_centre);
  const Eigen::Vector2f eye = ProjectToPixel(view, head.left_pupil);
  EXPECT_GT(BoxDifference(before, after, mouth + Eigen::Vector2f(0, 8), 10), 2000.0);
  EXPECT_EQ(BoxDifference(before, after, eye, 10), 0.0);
}

TEST(FaceRendererTest, TopologyChangesBetweenFramesAreUploaded) {
  auto r = MakeRenderer();
  ASSERT_NE(r, nullptr);
  const TestHead with_eyes = MakeTestHead(true);
  const TestHead without_eyes = MakeTestHead(false);
  const MotorVector y = NeutralMotorVector();
  const Eigen::Vector2f pupil = ProjectToPixel(r->View(y), with_eyes.left_pupil);
  EXPECT_LT(Luma(PixelAt(RenderOnce(r.get(), with_eyes.mesh, y), pupil)), 40);
  EXPECT_TRUE(IsSkinLike(PixelAt(RenderOnce(r.get(), without_eyes.mesh, y), pupil)));
  EXPECT_LT(Luma(PixelAt(RenderOnce(r.get(), with_eyes.mesh, y), pupil)), 40);
}

TEST(FaceRendererTest, MalformedMeshIsRejectedWithoutDrawing) {
  auto r = MakeRenderer();
  ASSERT_NE(r, nullptr);
  TestHead head = MakeTestHead();
  FaceMesh bad_index = head.mesh;
  bad_index.triangles.push_back({0, 1, static_cast<uint32_t>(bad_index.vertex_count())});
  Status s = r->Render(bad_index, NeutralMotorVector());
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << s.ToString();
  FaceMesh short_normals = head.mesh;
  short_normals.normals.pop_back();
  s = r->Render(short_normals, NeutralMotorVector());
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << s.ToString();
  // The renderer still works afterwards.
  EXPECT_TRUE(r->Render(head.mesh, NeutralMotorVector()).ok());
}

TEST(FaceRendererTest, TwoRenderersOfDifferentSizesCoexist) {
  auto a = MakeRenderer(200, 150);
  auto b = MakeRenderer(64, 96);
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  const TestHead head = MakeTestHead();
  const RgbImage ia = RenderOnce(a.get(), head.mesh, NeutralMotorVector());
  const RgbImage ib = RenderOnce(b.get(), head.mesh, NeutralMotorVector());
  EXPECT_EQ(ia.width, 200);
  EXPECT_EQ(ib.height, 96);
  EXPECT_GE(a->samples(), 1);
  std::printf("GL: %s, %d samples\n", a->gl_description().c_str(), a->samples());
}

TEST(FaceRendererTest, WindowModePresentsAndStillReadsBack) {
  RenderOptions options;
  options.width = 160;
  options.height = 120;
  options.mode = DisplayMode::kWindow;
  auto r = FaceRenderer::Create(options);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const TestHead head = MakeTestHead();
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE((*r)->Render(head.mesh, NeutralMotorVector()).ok());
    (*r)->Present();
  }
  EXPECT_FALSE((*r)->ShouldClose());
  auto image = (*r)->ReadImage();
  ASSERT_TRUE(image.ok());
  EXPECT_EQ(image->width, 160);
  const Eigen::Vector2f pupil = ProjectToPixel((*r)->View(NeutralMotorVector()), head.left_pupil);
  EXPECT_LT(Luma(PixelAt(*image, pupil)), 60);
}

TEST(FaceRendererTest, BadSizeIsInvalidArgument) {
  RenderOptions options;
  options.width = 0;
  auto r = FaceRenderer::Create(options);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace mimic
