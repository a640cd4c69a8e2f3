// Without an X display the renderer fails with one clear Status line instead
// of crashing. Needs no display by construction (it removes DISPLAY).
#include <gtest/gtest.h>

#include <cstdlib>

#include "common/render/face_renderer.h"

namespace mimic {
namespace {

TEST(NoDisplayTest, CreateFailsUnavailableWithOneLineReason) {
  ::unsetenv("DISPLAY");
  ::unsetenv("WAYLAND_DISPLAY");
  auto r = FaceRenderer::Create(RenderOptions{});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kUnavailable);
  const std::string line = r.status().ToString();
  EXPECT_EQ(line.find('\n'), std::string::npos) << line;
  EXPECT_NE(line.find("DISPLAY"), std::string::npos) << line;
  // Asking again fails the same way (GLFW is left uninitialised, not broken).
  auto again = FaceRenderer::Create(RenderOptions{});
  EXPECT_EQ(again.status().code(), StatusCode::kUnavailable);
}

}  // namespace
}  // namespace mimic
