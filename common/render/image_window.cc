#include "common/render/image_window.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <vector>

namespace mimic {
namespace {

Status GlError(const char* what) {
  const GLenum e = glGetError();
  if (e == GL_NO_ERROR) return Status::Ok();
  return Internal(std::string("OpenGL error ") + std::to_string(e) + " " + what);
}

}  // namespace

StatusOr<std::unique_ptr<ImageWindow>> ImageWindow::Create(int width, int height,
                                                           const std::string& title) {
  std::unique_ptr<ImageWindow> w(new ImageWindow());
  ContextOptions co;
  co.mode = DisplayMode::kWindow;
  co.width = width;
  co.height = height;
  co.title = title;
  MIMIC_ASSIGN_OR_RETURN(w->context_, GlfwContext::Create(co));
  w->context_->MakeCurrent();
  w->context_->FramebufferSize(&w->width_, &w->height_);
  glGenTextures(1, &w->texture_);
  glBindTexture(GL_TEXTURE_2D, w->texture_);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glGenFramebuffers(1, &w->fbo_);
  MIMIC_RETURN_IF_ERROR(GlError("creating the window's texture"));
  return w;
}

ImageWindow::~ImageWindow() {
  if (!context_) return;
  context_->MakeCurrent();
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  if (texture_) glDeleteTextures(1, &texture_);
}

Status ImageWindow::Show(const RgbImage& image) {
  if (image.empty() || image.bytes.size() != static_cast<size_t>(image.width) * image.height * 3) {
    return InvalidArgument("ImageWindow::Show: empty image or wrong byte count");
  }
  context_->MakeCurrent();
  context_->FramebufferSize(&width_, &height_);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  if (image.width != texture_width_ || image.height != texture_height_) {
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, image.width, image.height, 0, GL_RGB, GL_UNSIGNED_BYTE,
                 image.bytes.data());
    texture_width_ = image.width;
    texture_height_ = image.height;
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
    glFramebufferTexture2D(GL_READ_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture_, 0);
  } else {
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, image.width, image.height, GL_RGB, GL_UNSIGNED_BYTE,
                    image.bytes.data());
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  // The texture's row 0 is the picture's top; GL's framebuffer row 0 is the
  // bottom, so the blit flips.
  glBlitFramebuffer(0, 0, image.width, image.height, 0, height_, width_, 0, GL_COLOR_BUFFER_BIT,
                    GL_LINEAR);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  MIMIC_RETURN_IF_ERROR(GlError("showing a picture"));
  context_->SwapBuffers();
  context_->PollEvents();
  return Status::Ok();
}

void ImageWindow::PollEvents() { context_->PollEvents(); }

bool ImageWindow::ShouldClose() const { return context_->ShouldClose(); }

StatusOr<RgbImage> ImageWindow::ReadBack() {
  context_->MakeCurrent();
  if (texture_width_ == 0) return InvalidArgument("ImageWindow::ReadBack before any Show");
  // After a swap the back buffer's contents are undefined, so the last
  // picture is blitted again and read before it is presented.
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  glBlitFramebuffer(0, 0, texture_width_, texture_height_, 0, height_, width_, 0,
                    GL_COLOR_BUFFER_BIT, GL_LINEAR);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  std::vector<uint8_t> rgb(static_cast<size_t>(width_) * height_ * 3);
  glReadPixels(0, 0, width_, height_, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  MIMIC_RETURN_IF_ERROR(GlError("reading the window back"));
  RgbImage out(width_, height_);
  const size_t row = static_cast<size_t>(width_) * 3;
  for (int y = 0; y < height_; ++y) {
    std::copy_n(&rgb[static_cast<size_t>(height_ - 1 - y) * row], row,
                &out.bytes[out.offset(0, y)]);
  }
  return out;
}

}  // namespace mimic
