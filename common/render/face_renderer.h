// FaceRenderer: the receiver's (and the tools') one-call renderer. Owns a
// GLFW context (glfw_context.h) and a GL face pass (gl_face_pass.h) and
// turns (FaceMesh, head pose) into a frame: read back as an RgbImage
// (headless or window) and/or shown in the window.
//
//   auto r = FaceRenderer::Create({.width = 640, .height = 480});
//   if (!r.ok()) ...                       // no display, no GL 3.3
//   (*r)->Render(model.mesh(), motor);     // head pose from motor[kHeadTx..]
//   auto image = (*r)->ReadImage();        // or (*r)->Present() in a window
//
// Frames in flight: Render fences each frame and first waits for the
// previous frame's fence, so at most one frame is queued in the driver
// while the caller works on the next. Nothing else paces a headless
// renderer (no swap, no read-back): llvmpipe would queue scene after scene
// (each holding ~10-30 MB of binned triangles for the default face at 4x
// MSAA) and the process heap would grow with the queue; a "rendered" count
// would also count frames not yet drawn.
//
// Units: pixels for sizes; the mesh in millimetres (face_mesh.h); pose as in
// motor_set.h and camera.h.
//
// Thread-safety: not thread-safe; create, use and destroy it on one thread
// (GLFW's rules make that the main thread).
#pragma once

#include <memory>
#include <string>

#include "common/base/status.h"
#include "common/face/face_mesh.h"
#include "common/motor/motor_set.h"
#include "common/render/camera.h"
#include "common/render/face_texture.h"
#include "common/render/glfw_context.h"
#include "common/render/image.h"

struct __GLsync;  // GLsync is `struct __GLsync*` in the GL headers

namespace mimic {

class GlFacePass;
class GlOverlay;

struct RenderOptions {
  int width = 640;  // frame size in pixels
  int height = 480;
  DisplayMode mode = DisplayMode::kHeadless;
  int samples = 4;  // multisample anti-aliasing; clamped to the driver's maximum
  CameraOptions camera;
  std::string title = "Mimic";
};

class FaceRenderer {
 public:
  // kUnavailable when there is no display or no OpenGL 3.3 core context;
  // kInvalidArgument for a bad size.
  static StatusOr<std::unique_ptr<FaceRenderer>> Create(const RenderOptions& options);
  ~FaceRenderer();
  FaceRenderer(const FaceRenderer&) = delete;
  FaceRenderer& operator=(const FaceRenderer&) = delete;

  // Draws `mesh` posed by motor[kHeadTx..kHeadPitch] into the frame.
  Status Render(const FaceMesh& mesh, const MotorVector& motor);
  // The person's face on every mesh with the texture's vertex count (the
  // conformed head it was made for); an empty texture: the generic face.
  Status SetTexture(const FaceTexture& texture);
  // The texture's share from the next Render on, 0 (the generic face) to 1
  // (the person; the default): a cross-fade.
  void SetTextureWeight(float weight);
  // The last rendered frame.
  StatusOr<RgbImage> ReadImage();
  // Draws from the next Render on with `samples` and at `scale` of the
  // configured size (the live receiver's adaptive quality,
  // receiver/pipeline/render_quality.h). A window keeps its size: Present
  // scales the frame to it. ReadImage then returns the smaller frame, so a
  // caller that needs the configured size (a video) leaves this alone.
  // kInvalidArgument for scale outside (0, 1] or samples < 1.
  Status SetQuality(int samples, double scale);
  // Window mode: `overlay` is drawn over every presented frame, blended
  // by its alpha, its top-left corner at (x, y) in framebuffer pixels (see
  // FramebufferSize): the call's status (gl_overlay.h). An empty image
  // removes it. Headless: kept, never drawn (files hold the face alone).
  Status SetOverlay(const RgbaImage& overlay, int x, int y);
  // Window mode: shows the last frame (and the overlay) and processes
  // window events. Headless: processes events only.
  void Present();
  // Window mode: the window as Present shows it (the last frame scaled to
  // the window, the overlay over it), top row first; a screenshot of the
  // window itself. Headless: ReadImage().
  StatusOr<RgbImage> ReadWindow();
  // The window's framebuffer size in pixels (headless: the frame size).
  void FramebufferSize(int* width, int* height) const;
  // Window mode: sets the window's title (headless: nothing).
  void SetTitle(const std::string& title) { context_->SetTitle(title); }
  // Window mode: the user closed the window (or pressed Esc/Q).
  bool ShouldClose() const;

  // Where the renderer places the head for this pose (for projecting known
  // mesh points into the frame).
  ViewTransform View(const MotorVector& motor) const;

  int width() const;
  int height() const;
  int samples() const;  // multisample count actually in use
  const RenderOptions& options() const { return options_; }
  // GL_RENDERER and GL_VERSION, e.g. "llvmpipe (LLVM 15.0.6, 256 bits) / 4.5 ...".
  const std::string& gl_description() const { return gl_description_; }

 private:
  FaceRenderer() = default;
  RenderOptions options_;
  std::unique_ptr<GlfwContext> context_;
  std::unique_ptr<GlFacePass> pass_;    // destroyed before context_
  std::unique_ptr<GlOverlay> overlay_;  // made on the first SetOverlay
  std::string gl_description_;
  ::__GLsync* in_flight_ = nullptr;  // the last frame's fence (GLsync)
};

}  // namespace mimic
