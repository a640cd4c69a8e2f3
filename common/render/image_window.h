// ImageWindow: a window on screen that shows pictures composed on the CPU
// (RgbImage), for apps whose screen is a layout of camera frames, rendered
// faces and text rather than one 3-D scene — the live calibration screen.
// Each Show() uploads the picture into a texture and blits it to the
// window's framebuffer (no shaders), so the GL stays inside mimic_render.
//
// Esc, Q or the window's close button set ShouldClose() (glfw_context.h).
// ReadBack() returns what the last Show() put in the window's framebuffer,
// through glReadPixels: a screenshot of the window itself.
//
// Units: pixels. Thread-safety: not thread-safe; the main thread only
// (GLFW). Several GLFW contexts may live in one process (a FaceRenderer's
// hidden one next to this); each call makes this window's context current.
#pragma once

#include <memory>
#include <string>

#include "common/base/status.h"
#include "common/render/glfw_context.h"
#include "common/render/image.h"

namespace mimic {

class ImageWindow {
 public:
  // kUnavailable without a display; kInvalidArgument for a bad size.
  static StatusOr<std::unique_ptr<ImageWindow>> Create(int width, int height,
                                                       const std::string& title);
  ~ImageWindow();
  ImageWindow(const ImageWindow&) = delete;
  ImageWindow& operator=(const ImageWindow&) = delete;

  // Shows `image` scaled to the window's framebuffer and processes events.
  // kInvalidArgument for an empty image or a byte count that does not match.
  Status Show(const RgbImage& image);
  // Processes window events only (keys, close button).
  void PollEvents();
  bool ShouldClose() const;
  // The framebuffer as the last Show() left it, top row first.
  StatusOr<RgbImage> ReadBack();

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  ImageWindow() = default;
  std::unique_ptr<GlfwContext> context_;
  unsigned texture_ = 0;
  unsigned fbo_ = 0;
  int width_ = 0;
  int height_ = 0;
  int texture_width_ = 0;
  int texture_height_ = 0;
};

}  // namespace mimic
