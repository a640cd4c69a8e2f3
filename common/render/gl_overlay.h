// GlOverlay: an RgbaImage drawn over whatever the default framebuffer
// holds, blended by its alpha at a pixel position: the far face's call
// status card (receiver/output/call_status_card.h) on top of the face, at
// the window's own resolution, so it stays sharp when the face is drawn
// smaller (adaptive quality). The image is uploaded once per Set(); Draw
// is one textured quad.
//
// Units: pixels of the default framebuffer, (x, y) the image's top-left
// corner with y down (as in RgbImage).
// Thread-safety: not thread-safe; the GL context's thread, with the
// context current.
#pragma once

#include <memory>

#include "common/base/status.h"
#include "common/render/image.h"

namespace mimic {

class GlOverlay {
 public:
  // kInternal when the shaders do not compile.
  static StatusOr<std::unique_ptr<GlOverlay>> Create();
  ~GlOverlay();
  GlOverlay(const GlOverlay&) = delete;
  GlOverlay& operator=(const GlOverlay&) = delete;

  // The picture and where it goes; an empty image draws nothing.
  void Set(const RgbaImage& image, int x, int y);
  bool empty() const { return width_ == 0; }
  // Draws into the bound draw framebuffer of `fb_width` x `fb_height`.
  void Draw(int fb_width, int fb_height);

 private:
  GlOverlay() = default;
  unsigned program_ = 0, vao_ = 0, texture_ = 0;
  int rect_location_ = -1, sampler_location_ = -1;
  int width_ = 0, height_ = 0, x_ = 0, y_ = 0;
};

}  // namespace mimic
