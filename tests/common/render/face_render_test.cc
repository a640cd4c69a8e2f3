// The real face (common/face FaceModel) through the renderer under Xvfb:
// the frame shows a face, and expressions change the picture where they
// should: a smile the mouth, a blink one eye and not the mouth, an open jaw
// reveals the dark mouth interior. Regions come from projecting the rest
// mesh's own lip and eye vertices with the renderer's camera.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "common/face/expressions.h"
#include "common/face/face_model.h"
#include "common/render/face_renderer.h"
#include "common/render/materials.h"
#include "common/render/png.h"

namespace mimic {
namespace {

struct Box {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;  // inclusive pixel bounds
  void Add(const Eigen::Vector2f& p) {
    x0 = std::min(x0, static_cast<int>(std::floor(p.x())));
    y0 = std::min(y0, static_cast<int>(std::floor(p.y())));
    x1 = std::max(x1, static_cast<int>(std::floor(p.x())));
    y1 = std::max(y1, static_cast<int>(std::floor(p.y())));
  }
  Box Grown(int margin, const RgbImage& image) const {
    return {std::max(0, x0 - margin), std::max(0, y0 - margin),
            std::min(image.width - 1, x1 + margin), std::min(image.height - 1, y1 + margin)};
  }
  bool valid() const { return x1 >= x0 && y1 >= y0; }
};

bool IsEye(Material m) {
  return m == Material::kSclera || m == Material::kIris || m == Material::kPupil ||
         m == Material::kEyelid;
}

float Luma(Rgb c) { return 0.299f * c.r + 0.587f * c.g + 0.114f * c.b; }
bool IsSkinLike(Rgb c) { return c.r > c.g + 15 && c.g > c.b && c.r > 120; }
bool IsScleraLike(Rgb c) {
  const int hi = std::max({c.r, c.g, c.b}), lo = std::min({c.r, c.g, c.b});
  return Luma(c) > 150 && hi - lo < 40;
}
bool IsMouthDark(Rgb c) { return Luma(c) < 60; }

// Mean absolute channel difference per pixel inside `box`.
double MeanDifference(const RgbImage& a, const RgbImage& b, const Box& box) {
  double sum = 0;
  int n = 0;
  for (int y = box.y0; y <= box.y1; ++y) {
    for (int x = box.x0; x <= box.x1; ++x, ++n) {
      const Rgb p = a.at(x, y), q = b.at(x, y);
      sum += std::abs(p.r - q.r) + std::abs(p.g - q.g) + std::abs(p.b - q.b);
    }
  }
  return n ? sum / n : 0;
}

template <typename Pred>
int Count(const RgbImage& image, const Box& box, Pred pred) {
  int n = 0;
  for (int y = box.y0; y <= box.y1; ++y) {
    for (int x = box.x0; x <= box.x1; ++x) n += pred(image.at(x, y));
  }
  return n;
}

class FaceRenderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    RenderOptions options;  // the shipped defaults: 640x480, 4x MSAA
    auto r = FaceRenderer::Create(options);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    renderer_ = std::move(r).value();
    const FaceMesh& rest = model_.rest_mesh();
    const ViewTransform view = renderer_->View(NeutralMotorVector());
    Box mouth, left_eye, right_eye;
    for (size_t i = 0; i < rest.vertex_count(); ++i) {
      const Eigen::Vector3f& p = rest.positions[i];
      // Only the front of the face: parts behind it are hidden anyway.
      if (rest.normals[i].z() < 0.2f) continue;
      const Eigen::Vector2f px = ProjectToPixel(view, p);
      if (rest.materials[i] == Material::kLip) mouth.Add(px);
      if (IsEye(rest.materials[i])) (p.x() > 0 ? left_eye : right_eye).Add(px);
    }
    ASSERT_TRUE(mouth.valid() && left_eye.valid() && right_eye.valid());
    const RgbImage probe(renderer_->width(), renderer_->height());
    mouth_ = mouth.Grown(6, probe);
    left_eye_ = left_eye.Grown(2, probe);
    right_eye_ = right_eye.Grown(2, probe);
    neutral_ = Render("neutral");
  }

  RgbImage Render(const std::string& expression) {
    const std::optional<MotorVector> y = FindExpression(expression);
    EXPECT_TRUE(y.has_value()) << expression;
    if (!y) return RgbImage();
    model_.Settle(*y);
    const Status s = renderer_->Render(model_.mesh(), *y);
    EXPECT_TRUE(s.ok()) << s.ToString();
    auto image = renderer_->ReadImage();
    EXPECT_TRUE(image.ok()) << image.status().ToString();
    if (!image.ok()) return RgbImage();
    if (const char* dir = std::getenv("MIMIC_TEST_DUMP_DIR")) {
      EXPECT_TRUE(WritePng(std::string(dir) + "/face_" + expression + ".png", *image).ok());
    }
    return *image;
  }

  FaceModel model_;
  std::unique_ptr<FaceRenderer> renderer_;
  Box mouth_, left_eye_, right_eye_;
  RgbImage neutral_;
};

TEST_F(FaceRenderTest, NeutralFaceIsNotBlankAndShowsItsMaterials) {
  ASSERT_FALSE(neutral_.empty());
  const Box all{0, 0, neutral_.width - 1, neutral_.height - 1};
  double sum = 0, sum2 = 0;
  for (size_t i = 0; i < neutral_.bytes.size(); i += 3) {
    const float l = Luma({neutral_.bytes[i], neutral_.bytes[i + 1], neutral_.bytes[i + 2]});
    sum += l;
    sum2 += l * l;
  }
  const double n = static_cast<double>(neutral_.width) * neutral_.height;
  EXPECT_GT(sum2 / n - (sum / n) * (sum / n), 200.0) << "pixel variance";
  EXPECT_GT(Count(neutral_, all, IsSkinLike), n * 0.10) << "skin-coloured pixels";
  EXPECT_GT(Count(neutral_, mouth_, [](Rgb c) { return c.r > c.g + 50; }), 30) << "red lips";
  EXPECT_GT(Count(neutral_, left_eye_, IsScleraLike), 20) << "left eye white";
  EXPECT_GT(Count(neutral_, right_eye_, IsScleraLike), 20) << "right eye white";
  EXPECT_EQ(neutral_.at(0, 0), kBackground);
}

TEST_F(FaceRenderTest, SmileChangesTheMouthRegion) {
  const RgbImage smile = Render("smile");
  const double mouth = MeanDifference(neutral_, smile, mouth_);
  EXPECT_GT(mouth, 8.0) << "the mouth must visibly change";
  EXPECT_GT(mouth, 2 * MeanDifference(neutral_, smile, left_eye_));
}

TEST_F(FaceRenderTest, BlinkLeftClosesOnlyTheLeftEye) {
  const RgbImage blink = Render("blink_left");
  const int white_before = Count(neutral_, left_eye_, IsScleraLike);
  const int white_after = Count(blink, left_eye_, IsScleraLike);
  EXPECT_LT(white_after, white_before / 5) << "the lid covers the left eye";
  EXPECT_GT(MeanDifference(neutral_, blink, left_eye_), 8.0);
  EXPECT_LT(MeanDifference(neutral_, blink, mouth_), 1.0) << "the mouth does not move";
  EXPECT_GT(Count(blink, right_eye_, IsScleraLike),
            Count(neutral_, right_eye_, IsScleraLike) * 4 / 5)
      << "the right eye stays open";
}

TEST_F(FaceRenderTest, BlinkRightMirrorsBlinkLeft) {
  const RgbImage blink = Render("blink_right");
  EXPECT_LT(Count(blink, right_eye_, IsScleraLike), Count(neutral_, right_eye_, IsScleraLike) / 5);
  EXPECT_GT(Count(blink, left_eye_, IsScleraLike),
            Count(neutral_, left_eye_, IsScleraLike) * 4 / 5);
}

TEST_F(FaceRenderTest, OpenJawShowsTheDarkMouthInterior) {
  const RgbImage open = Render("jaw_open");
  const Box below{mouth_.x0, mouth_.y0, mouth_.x1,
                  std::min(open.height - 1, mouth_.y1 + (mouth_.y1 - mouth_.y0))};
  const int dark_before = Count(neutral_, below, IsMouthDark);
  const int dark_after = Count(open, below, IsMouthDark);
  EXPECT_GT(dark_after, dark_before + 150) << dark_before << " -> " << dark_after;
  EXPECT_LT(MeanDifference(neutral_, open, left_eye_), 4.0);
}

}  // namespace
}  // namespace mimic

namespace mimic {
namespace {

// The adaptive quality's lower levels (receiver/pipeline/render_quality.h):
// the same face, fewer samples and pixels, the same framing.
TEST_F(FaceRenderTest, ALowerQualityDrawsTheSameFaceSmaller) {
  ASSERT_TRUE(renderer_->SetQuality(1, 0.5).ok());
  const RgbImage half = Render("neutral");
  ASSERT_EQ(half.width, neutral_.width / 2);
  ASSERT_EQ(half.height, neutral_.height / 2);
  EXPECT_EQ(renderer_->samples(), 1);
  const Box all{0, 0, half.width - 1, half.height - 1};
  const Box full{0, 0, neutral_.width - 1, neutral_.height - 1};
  // Skin covers the same share of the frame (within 2 points).
  const double share_half = Count(half, all, IsSkinLike) / double(half.width * half.height);
  const double share_full = Count(neutral_, full, IsSkinLike) / double(neutral_.width * neutral_.height);
  EXPECT_NEAR(share_half, share_full, 0.02);
  // And back.
  ASSERT_TRUE(renderer_->SetQuality(4, 1.0).ok());
  EXPECT_EQ(Render("neutral").width, neutral_.width);
  EXPECT_FALSE(renderer_->SetQuality(1, 0.0).ok());
  EXPECT_FALSE(renderer_->SetQuality(0, 1.0).ok());
}

}  // namespace
}  // namespace mimic
