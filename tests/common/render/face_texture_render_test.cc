// The personalised face through the GL pass under Xvfb: a texture changes
// the picture where the face is, green where the picture is green, leaves
// the background exactly as it was, and an empty texture (or one made for
// another mesh) gives the generic face back bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/appearance/appearance.h"
#include "common/face/face_model.h"
#include "common/render/face_renderer.h"
#include "common/render/materials.h"

namespace mimic {
namespace {

// A green picture the frontal default head fills (eye centres at (100, 90),
// 1.5 px/mm).
Appearance GreenAppearance() {
  cv::Mat green(300, 200, CV_8UC3, cv::Scalar(40, 200, 40));
  Appearance a;
  cv::imencode(".jpg", green, a.jpeg, {cv::IMWRITE_JPEG_QUALITY, 90});
  a.texture_width = 200;
  a.texture_height = 300;
  a.projection.scale_px_per_mm = 1.5f;
  a.projection.offset_px = {100, 90};
  return a;
}

class FaceTextureRenderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto r = FaceRenderer::Create({.width = 320, .height = 240, .samples = 1});
    if (!r.ok() && std::getenv("DISPLAY") == nullptr) GTEST_SKIP() << r.status().ToString();
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    renderer_ = std::move(*r);
  }
  RgbImage Draw() {
    EXPECT_TRUE(renderer_->Render(model_.mesh(), NeutralMotorVector()).ok());
    StatusOr<RgbImage> image = renderer_->ReadImage();
    EXPECT_TRUE(image.ok());
    return image.ok() ? *image : RgbImage();
  }
  FaceModel model_;
  std::unique_ptr<FaceRenderer> renderer_;
};

TEST_F(FaceTextureRenderTest, TheTextureShowsOnTheFaceAndNotInTheBackground) {
  const RgbImage generic = Draw();
  StatusOr<FaceTexture> texture = MakeFaceTexture(GreenAppearance(), model_.rest_mesh());
  ASSERT_TRUE(texture.ok()) << texture.status().ToString();
  ASSERT_TRUE(renderer_->SetTexture(*texture).ok());
  const RgbImage personal = Draw();

  // Where the renderer puts the cheeks and the forehead, and the corners.
  const ViewTransform view = renderer_->View(NeutralMotorVector());
  int greener = 0, points = 0;
  for (const Eigen::Vector3f& p : {Eigen::Vector3f(-35, -40, 30), Eigen::Vector3f(35, -40, 30),
                                   Eigen::Vector3f(0, 35, 40), Eigen::Vector3f(0, -85, 35)}) {
    // The front-most surface point under (x, y): the rest vertex nearest.
    Eigen::Vector3f best = p;
    float d = 1e9f;
    for (const Eigen::Vector3f& v : model_.rest_mesh().positions) {
      const float e = (v.head<2>() - p.head<2>()).norm() - 0.01f * v.z();
      if (e < d) d = e, best = v;
    }
    const Eigen::Vector2f u = ProjectToPixel(view, best);
    const Rgb g = generic.at(static_cast<int>(u.x()), static_cast<int>(u.y()));
    const Rgb q = personal.at(static_cast<int>(u.x()), static_cast<int>(u.y()));
    ++points;
    if (q.g > q.r + 60 && !(g.g > g.r)) ++greener;
  }
  EXPECT_EQ(greener, points) << "the texture's green on the cheeks, forehead and chin";
  for (int y : {0, 1, 238, 239}) {
    for (int x : {0, 1, 318, 319}) {
      EXPECT_EQ(personal.at(x, y), generic.at(x, y)) << x << "," << y;
      EXPECT_EQ(personal.at(x, y), kBackground);
    }
  }

  // An empty texture: the generic face again, bit for bit.
  ASSERT_TRUE(renderer_->SetTexture(FaceTexture{}).ok());
  EXPECT_EQ(Draw().bytes, generic.bytes);
}

TEST_F(FaceTextureRenderTest, ATextureForAnotherMeshIsNotDrawn) {
  const RgbImage generic = Draw();
  FaceModel other(Conformation{.face_width = 0.8f});
  StatusOr<FaceTexture> texture = MakeFaceTexture(GreenAppearance(), other.rest_mesh());
  ASSERT_TRUE(texture.ok());
  texture->uvw.pop_back();  // another vertex count
  texture->rest_normal.pop_back();
  texture->offset.pop_back();
  ASSERT_TRUE(renderer_->SetTexture(*texture).ok());
  EXPECT_EQ(Draw().bytes, generic.bytes);
}

TEST_F(FaceTextureRenderTest, MismatchedArraysAreRefused) {
  StatusOr<FaceTexture> texture = MakeFaceTexture(GreenAppearance(), model_.rest_mesh());
  ASSERT_TRUE(texture.ok());
  texture->rest_normal.pop_back();
  EXPECT_EQ(renderer_->SetTexture(*texture).code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace mimic
