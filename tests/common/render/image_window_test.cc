// ImageWindow under Xvfb: what Show() puts in the window is what ReadBack()
// returns (top row on top), pictures are scaled to the window, bad
// pictures are refused.
#include "common/render/image_window.h"

#include <gtest/gtest.h>

namespace mimic {
namespace {

RgbImage Gradient(int w, int h) {
  RgbImage img(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      img.set(x, y,
              {static_cast<uint8_t>(x * 4), static_cast<uint8_t>(y * 5),
               static_cast<uint8_t>(x < w / 2 ? 200 : 30)});
    }
  }
  return img;
}

TEST(ImageWindowTest, ReadBackReturnsTheShownPictureTopRowFirst) {
  auto window = ImageWindow::Create(64, 48, "image window test");
  ASSERT_TRUE(window.ok()) << window.status().message();
  const RgbImage img = Gradient(64, 48);
  ASSERT_TRUE((*window)->Show(img).ok());
  auto back = (*window)->ReadBack();
  ASSERT_TRUE(back.ok()) << back.status().message();
  ASSERT_EQ(back->width, 64);
  ASSERT_EQ(back->height, 48);
  EXPECT_EQ(back->at(0, 0), img.at(0, 0));
  EXPECT_EQ(back->at(63, 47), img.at(63, 47));
  EXPECT_EQ(back->bytes, img.bytes);
  EXPECT_FALSE((*window)->ShouldClose());
}

TEST(ImageWindowTest, ScalesASmallerPictureToTheWindow) {
  auto window = ImageWindow::Create(64, 48, "image window test");
  ASSERT_TRUE(window.ok()) << window.status().message();
  RgbImage img(32, 24, {10, 20, 30});
  FillRect(0, 0, 16, 12, {250, 0, 0}, &img);  // top-left quarter red
  ASSERT_TRUE((*window)->Show(img).ok());
  auto back = (*window)->ReadBack();
  ASSERT_TRUE(back.ok()) << back.status().message();
  ASSERT_EQ(back->width, 64);
  EXPECT_EQ(back->at(10, 10), (Rgb{250, 0, 0}));
  EXPECT_EQ(back->at(50, 10), (Rgb{10, 20, 30}));
  EXPECT_EQ(back->at(10, 40), (Rgb{10, 20, 30}));
}

TEST(ImageWindowTest, RefusesAnEmptyOrInconsistentPicture) {
  auto window = ImageWindow::Create(32, 32, "image window test");
  ASSERT_TRUE(window.ok()) << window.status().message();
  EXPECT_FALSE((*window)->ReadBack().ok());  // nothing shown yet
  EXPECT_EQ((*window)->Show(RgbImage()).code(), StatusCode::kInvalidArgument);
  RgbImage bad(8, 8);
  bad.bytes.resize(10);
  EXPECT_EQ((*window)->Show(bad).code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace mimic
