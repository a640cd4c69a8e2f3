// TextPainter with Debian's DejaVu Sans: text lands where it is asked to,
// in its colour, wider strings measure wider, Fit cuts with an ellipsis,
// malformed UTF-8 is replaced, a missing font is a clear error.
#include "common/render/text_painter.h"

#include <gtest/gtest.h>

namespace mimic {
namespace {

std::unique_ptr<TextPainter> Painter() {
  auto p = TextPainter::Open(kDefaultFont);
  EXPECT_TRUE(p.ok()) << p.status().message();
  return p.ok() ? std::move(*p) : nullptr;
}

// The bounding box of pixels that differ from `background`.
struct Box {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
};
Box Inked(const RgbImage& img, Rgb background) {
  Box b;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      if (img.at(x, y) == background) continue;
      b.x0 = std::min(b.x0, x), b.y0 = std::min(b.y0, y);
      b.x1 = std::max(b.x1, x), b.y1 = std::max(b.y1, y);
    }
  }
  return b;
}

TEST(TextPainterTest, DrawsOnTheBaselineFromTheGivenX) {
  auto p = Painter();
  ASSERT_TRUE(p);
  RgbImage img(200, 60, {0, 0, 0});
  const int end = p->Draw("Hello", 20, 40, 20, {255, 255, 255}, &img);
  const Box b = Inked(img, {0, 0, 0});
  ASSERT_GE(b.x1, 0) << "nothing drawn";
  EXPECT_NEAR(b.x0, 20, 3);
  EXPECT_LE(b.y1, 40);  // "Hello" has no descender
  EXPECT_GE(b.y0, 40 - 20);
  EXPECT_GT(b.y1 - b.y0, 10);  // cap height of a 20 px font
  EXPECT_EQ(end, 20 + p->Measure("Hello", 20));
  EXPECT_NEAR(end, b.x1, 4);
}

TEST(TextPainterTest, InkIsTheColourAskedFor) {
  auto p = Painter();
  ASSERT_TRUE(p);
  RgbImage img(120, 60, {0, 0, 0});
  p->Draw("IIII", 10, 45, 40, {255, 0, 0}, &img);
  int full = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const Rgb c = img.at(x, y);
      EXPECT_EQ(c.g, 0);
      EXPECT_EQ(c.b, 0);
      full += c.r == 255;
    }
  EXPECT_GT(full, 100);  // the stems' insides are fully covered
}

TEST(TextPainterTest, RgbaTextCarriesItsCoverageInAlpha) {
  auto p = Painter();
  ASSERT_TRUE(p);
  RgbaImage img(100, 40);
  p->Draw("Mimic", 4, 30, 22, {10, 200, 30}, &img);
  int opaque = 0, partial = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const int a = img.alpha(x, y);
      opaque += a == 255;
      partial += a > 0 && a < 255;
      if (a > 0) {
        EXPECT_EQ(img.at(x, y), (Rgb{10, 200, 30}));
      }
    }
  EXPECT_GT(opaque, 20);
  EXPECT_GT(partial, 20);  // anti-aliased edges
}

TEST(TextPainterTest, MeasureGrowsWithTheTextAndTheSize) {
  auto p = Painter();
  ASSERT_TRUE(p);
  EXPECT_EQ(p->Measure("", 16), 0);
  EXPECT_GT(p->Measure("connected", 16), p->Measure("connect", 16));
  EXPECT_GT(p->Measure("connected", 32), p->Measure("connected", 16) * 3 / 2);
  EXPECT_GT(p->Ascent(20), p->Descent(20));
  EXPECT_GT(p->Descent(20), 0);
}

TEST(TextPainterTest, FitCutsWithAnEllipsisOnlyWhenNeeded) {
  auto p = Painter();
  ASSERT_TRUE(p);
  EXPECT_EQ(p->Fit("bob", 16, 200), "bob");
  const std::string cut = p->Fit("listening on 0.0.0.0:5004 for a long time", 16, 120);
  EXPECT_LE(p->Measure(cut, 16), 120);
  EXPECT_EQ(cut.substr(cut.size() - 3), "\xe2\x80\xa6");
  EXPECT_EQ(cut.rfind("listening", 0), 0u);
  // Cuts between characters, never inside one.
  const std::string dashes = p->Fit("\xe2\x80\x94\xe2\x80\x94\xe2\x80\x94\xe2\x80\x94", 16, 40);
  EXPECT_EQ((dashes.size() - 3) % 3, 0u);
}

TEST(TextPainterTest, MalformedUtf8BecomesReplacementCharacters) {
  EXPECT_EQ(DecodeUtf8("a\xe2\x80\x94z"), (std::vector<uint32_t>{'a', 0x2014, 'z'}));
  EXPECT_EQ(DecodeUtf8("a\xff"
                       "b"),
            (std::vector<uint32_t>{'a', 0xfffd, 'b'}));
  EXPECT_EQ(DecodeUtf8("\xe2\x80"), (std::vector<uint32_t>{0xfffd, 0xfffd}));
}

TEST(TextPainterTest, AMissingFontIsNotFound) {
  auto p = TextPainter::Open("/nonexistent/font.ttf");
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.status().code(), StatusCode::kNotFound);
  EXPECT_NE(p.status().message().find("/nonexistent/font.ttf"), std::string::npos);
}

}  // namespace
}  // namespace mimic
