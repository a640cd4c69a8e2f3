// Platform glue: a GLFW window owning an OpenGL 3.3 core context, either
// shown on screen (kWindow) or hidden (kHeadless; under Xvfb through
// `xvfb-run -a`, drawing goes to an offscreen framebuffer object and the
// window is never mapped). Nothing here draws; gl_face_pass.h does, so the
// drawing code does not know which platform made its context (the split of
// Dear ImGui's imgui_impl_glfw / imgui_impl_opengl3).
//
// GLFW is process-global: the first context initialises it and the last
// one destroyed terminates it. A missing display or an OpenGL older than
// 3.3 core is a Status (kUnavailable) with GLFW's own one-line reason, not
// a crash. A display that exists but refuses a connection for a moment (a
// loaded Xvfb) is retried for up to 0.8 s before giving up.
//
// Thread-safety: GLFW requires every call here on the process's main
// thread; use one context per thread at most and keep it on that thread.
#pragma once

#include <memory>
#include <string>

#include "common/base/status.h"

struct GLFWwindow;

namespace mimic {

enum class DisplayMode {
  kHeadless,  // hidden window; read frames back, never shown
  kWindow,    // a visible window; frames are also presented
};

struct ContextOptions {
  DisplayMode mode = DisplayMode::kHeadless;
  int width = 640;  // window size in screen coordinates (kWindow)
  int height = 480;
  std::string title = "Mimic";
};

class GlfwContext {
 public:
  static StatusOr<std::unique_ptr<GlfwContext>> Create(const ContextOptions& options);
  ~GlfwContext();
  GlfwContext(const GlfwContext&) = delete;
  GlfwContext& operator=(const GlfwContext&) = delete;

  void MakeCurrent();
  // Window mode: shows the back buffer. Headless: does nothing.
  void SwapBuffers();
  // The window's title (headless: nothing to show).
  void SetTitle(const std::string& title);
  // Processes window events (close button, resize, keys).
  void PollEvents();
  // True once the user asked to close the window (or pressed Escape / Q).
  bool ShouldClose() const;
  // The default framebuffer's size in pixels (may differ from the window
  // size on high-density screens).
  void FramebufferSize(int* width, int* height) const;
  DisplayMode mode() const { return mode_; }

 private:
  GlfwContext(GLFWwindow* window, DisplayMode mode) : window_(window), mode_(mode) {}
  GLFWwindow* window_;
  DisplayMode mode_;
};

}  // namespace mimic
