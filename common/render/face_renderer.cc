#include "common/render/face_renderer.h"

#include <algorithm>
#include <vector>

#include <epoxy/gl.h>

#include "common/render/gl_face_pass.h"
#include "common/render/gl_overlay.h"

namespace mimic {
namespace {

// A frame that has not rasterised in this long is not waited for further
// (the driver is stuck or the machine is starved); drawing goes on.
constexpr GLuint64 kFrameWaitNs = 2'000'000'000;

}  // namespace

StatusOr<std::unique_ptr<FaceRenderer>> FaceRenderer::Create(const RenderOptions& options) {
  if (options.width <= 0 || options.height <= 0 || options.width > 8192 || options.height > 8192) {
    return InvalidArgument("render size " + std::to_string(options.width) + "x" +
                           std::to_string(options.height) + " outside 1..8192");
  }
  std::unique_ptr<FaceRenderer> r(new FaceRenderer());
  r->options_ = options;
  ContextOptions context_options;
  context_options.mode = options.mode;
  context_options.width = options.width;
  context_options.height = options.height;
  context_options.title = options.title;
  MIMIC_ASSIGN_OR_RETURN(r->context_, GlfwContext::Create(context_options));
  r->context_->MakeCurrent();
  auto text = [](GLenum name) {
    const GLubyte* s = glGetString(name);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  r->gl_description_ = text(GL_RENDERER) + " / " + text(GL_VERSION);
  MIMIC_ASSIGN_OR_RETURN(r->pass_,
                         GlFacePass::Create(options.width, options.height, options.samples));
  return r;
}

FaceRenderer::~FaceRenderer() {
  if (context_) context_->MakeCurrent();
  if (in_flight_ != nullptr) glDeleteSync(in_flight_);
  overlay_.reset();
  pass_.reset();
}

void FaceRenderer::SetTextureWeight(float weight) { pass_->SetTextureWeight(weight); }

Status FaceRenderer::SetTexture(const FaceTexture& texture) {
  context_->MakeCurrent();
  return pass_->SetTexture(texture);
}

Status FaceRenderer::Render(const FaceMesh& mesh, const MotorVector& motor) {
  context_->MakeCurrent();
  MIMIC_RETURN_IF_ERROR(pass_->Upload(mesh));
  MIMIC_RETURN_IF_ERROR(pass_->Draw(View(motor)));
  // One frame in flight (header): wait for the previous frame's fence,
  // then fence and flush this one so it rasterises while the caller works.
  if (in_flight_ != nullptr) {
    glClientWaitSync(in_flight_, GL_SYNC_FLUSH_COMMANDS_BIT, kFrameWaitNs);
    glDeleteSync(in_flight_);
  }
  in_flight_ = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
  glFlush();
  return Status::Ok();
}

StatusOr<RgbImage> FaceRenderer::ReadImage() {
  context_->MakeCurrent();
  return pass_->ReadBack();
}

Status FaceRenderer::SetQuality(int samples, double scale) {
  if (!(scale > 0 && scale <= 1) || samples < 1) {
    return InvalidArgument("render quality: scale must be in (0, 1] and samples >= 1");
  }
  context_->MakeCurrent();
  if (in_flight_ != nullptr) {
    glClientWaitSync(in_flight_, GL_SYNC_FLUSH_COMMANDS_BIT, kFrameWaitNs);
    glDeleteSync(in_flight_);
    in_flight_ = nullptr;
  }
  // Even sizes, as the full-size ones: video encoders and the blit like them.
  auto scaled = [scale](int full) { return std::max(16, static_cast<int>(full * scale) / 2 * 2); };
  MIMIC_ASSIGN_OR_RETURN(
      auto pass, GlFacePass::Create(scaled(options_.width), scaled(options_.height), samples));
  pass_ = std::move(pass);  // the old pass keeps drawing if the new one fails
  return Status::Ok();
}

void FaceRenderer::Present() {
  context_->MakeCurrent();
  if (context_->mode() == DisplayMode::kWindow) {
    int w = 0, h = 0;
    context_->FramebufferSize(&w, &h);
    pass_->BlitToDefault(w, h);
    if (overlay_) overlay_->Draw(w, h);
    context_->SwapBuffers();
  }
  context_->PollEvents();
}

Status FaceRenderer::SetOverlay(const RgbaImage& overlay, int x, int y) {
  context_->MakeCurrent();
  if (!overlay_) {
    if (overlay.empty()) return Status::Ok();
    MIMIC_ASSIGN_OR_RETURN(overlay_, GlOverlay::Create());
  }
  overlay_->Set(overlay, x, y);
  return Status::Ok();
}

StatusOr<RgbImage> FaceRenderer::ReadWindow() {
  if (context_->mode() != DisplayMode::kWindow) return ReadImage();
  context_->MakeCurrent();
  int w = 0, h = 0;
  context_->FramebufferSize(&w, &h);
  // After a swap the back buffer is undefined: draw it again, read it
  // before it is presented.
  pass_->BlitToDefault(w, h);
  if (overlay_) overlay_->Draw(w, h);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  std::vector<uint8_t> rgb(static_cast<size_t>(w) * h * 3);
  glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
  if (glGetError() != GL_NO_ERROR) return Internal("OpenGL error reading the window back");
  RgbImage out(w, h);
  const size_t row = static_cast<size_t>(w) * 3;
  for (int y = 0; y < h; ++y) {
    std::copy_n(&rgb[static_cast<size_t>(h - 1 - y) * row], row, &out.bytes[out.offset(0, y)]);
  }
  return out;
}

void FaceRenderer::FramebufferSize(int* width, int* height) const {
  if (context_->mode() == DisplayMode::kWindow) {
    context_->FramebufferSize(width, height);
  } else {
    *width = options_.width;
    *height = options_.height;
  }
}

bool FaceRenderer::ShouldClose() const { return context_->ShouldClose(); }

ViewTransform FaceRenderer::View(const MotorVector& motor) const {
  return MakeViewTransform(options_.camera, motor, options_.width, options_.height);
}

int FaceRenderer::width() const { return pass_->width(); }
int FaceRenderer::height() const { return pass_->height(); }
int FaceRenderer::samples() const { return pass_->samples(); }

}  // namespace mimic
