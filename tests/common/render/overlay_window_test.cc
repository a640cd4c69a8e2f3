// FaceRenderer's overlay in a window under Xvfb: what ReadWindow returns is
// the face with the overlay blended over it at the asked position, by its
// alpha; files (ReadImage) keep the face alone; an empty overlay removes it.
#include <gtest/gtest.h>

#include "common/render/face_renderer.h"
#include "tests/common/render/test_mesh.h"

namespace mimic {
namespace {

std::unique_ptr<FaceRenderer> Window() {
  RenderOptions o;
  o.width = 320;
  o.height = 240;
  o.mode = DisplayMode::kWindow;
  o.samples = 1;
  o.title = "overlay window test";
  auto r = FaceRenderer::Create(o);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  return r.ok() ? std::move(*r) : nullptr;
}

TEST(OverlayWindowTest, TheOverlayIsBlendedOverTheFaceWhereAsked) {
  auto r = Window();
  ASSERT_TRUE(r);
  const auto head = testing::MakeTestHead();
  ASSERT_TRUE(r->Render(head.mesh, MotorVector::Zero()).ok());
  r->Present();
  auto plain = r->ReadWindow();
  ASSERT_TRUE(plain.ok()) << plain.status().ToString();
  int w = 0, h = 0;
  r->FramebufferSize(&w, &h);
  ASSERT_EQ(plain->width, w);
  ASSERT_EQ(plain->height, h);

  // Left half opaque red, right half blue at half opacity, placed at (20, 30).
  RgbaImage overlay(40, 20);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 40; ++x) {
      uint8_t* p = &overlay.bytes[overlay.offset(x, y)];
      if (x < 20)
        p[0] = 255, p[3] = 255;
      else
        p[2] = 255, p[3] = 128;
    }
  ASSERT_TRUE(r->SetOverlay(overlay, 20, 30).ok());
  ASSERT_TRUE(r->Render(head.mesh, MotorVector::Zero()).ok());
  r->Present();
  auto shown = r->ReadWindow();
  ASSERT_TRUE(shown.ok());
  EXPECT_EQ(shown->at(25, 35), (Rgb{255, 0, 0}));  // top-left of the opaque half
  EXPECT_EQ(shown->at(39, 49), (Rgb{255, 0, 0}));  // its bottom-right pixel
  const Rgb under = plain->at(50, 40), mixed = shown->at(50, 40);
  EXPECT_NEAR(mixed.b, (under.b + 255) / 2, 3);  // blended half
  EXPECT_NEAR(mixed.r, under.r / 2, 3);
  EXPECT_EQ(shown->at(19, 35), plain->at(19, 35));  // outside: the face as it was
  EXPECT_EQ(shown->at(25, 29), plain->at(25, 29));
  EXPECT_EQ(shown->at(25, 50), plain->at(25, 50));

  // The frame itself (what videos get) has no overlay.
  auto frame = r->ReadImage();
  ASSERT_TRUE(frame.ok());
  EXPECT_NE(frame->at(25, 35), (Rgb{255, 0, 0}));

  ASSERT_TRUE(r->SetOverlay(RgbaImage(), 0, 0).ok());
  r->Present();
  auto cleared = r->ReadWindow();
  ASSERT_TRUE(cleared.ok());
  EXPECT_EQ(cleared->at(25, 35), plain->at(25, 35));
}

}  // namespace
}  // namespace mimic
