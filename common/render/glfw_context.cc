#include "common/render/glfw_context.h"

// epoxy before GLFW so GLFW does not pull in the system GL header (separate
// include blocks keep clang-format from sorting them).
#include <epoxy/gl.h>

#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <mutex>
#include <thread>

namespace mimic {
namespace {

// Attempts after the first to open an existing display: 25 ms doubling,
// 775 ms in all.
constexpr int kDisplayRetries = 5;

std::mutex g_mutex;  // guards the two globals below
int g_live_contexts = 0;
std::string g_last_error;

void OnGlfwError(int /*code*/, const char* description) {
  g_last_error = description ? description : "unknown GLFW error";
}

std::string TakeLastError() {
  std::string e = g_last_error.empty() ? std::string("no reason given") : g_last_error;
  g_last_error.clear();
  // Status messages are one line.
  std::replace(e.begin(), e.end(), '\n', ' ');
  return e;
}

void OnKey(GLFWwindow* window, int key, int /*scancode*/, int action, int /*mods*/) {
  if (action == GLFW_PRESS && (key == GLFW_KEY_ESCAPE || key == GLFW_KEY_Q)) {
    glfwSetWindowShouldClose(window, GLFW_TRUE);
  }
}

}  // namespace

StatusOr<std::unique_ptr<GlfwContext>> GlfwContext::Create(const ContextOptions& options) {
  if (options.width <= 0 || options.height <= 0 || options.width > 16384 ||
      options.height > 16384) {
    return InvalidArgument("window size " + std::to_string(options.width) + "x" +
                           std::to_string(options.height) + " outside 1..16384");
  }
  std::lock_guard<std::mutex> lock(g_mutex);
  glfwSetErrorCallback(OnGlfwError);
  if (g_live_contexts == 0) {
    const char* display = std::getenv("DISPLAY");
    const bool have_display = display != nullptr && *display != '\0';
    // A busy X server (Xvfb on a loaded machine) refuses connections while
    // its listen backlog is full (EAGAIN), so opening a display that exists
    // is retried briefly; a missing DISPLAY fails at once.
    bool ok = glfwInit() == GLFW_TRUE;
    for (int attempt = 0; !ok && have_display && attempt < kDisplayRetries; ++attempt) {
      std::this_thread::sleep_for(std::chrono::milliseconds(25 << attempt));
      ok = glfwInit() == GLFW_TRUE;
    }
    if (!ok) {
      return Unavailable("no display for OpenGL (" + TakeLastError() +
                         (have_display ? "" : "; DISPLAY is not set") +
                         "); run under `xvfb-run -a` or deploy/with-display.sh");
    }
  }
  glfwDefaultWindowHints();
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, options.mode == DisplayMode::kWindow ? GLFW_TRUE : GLFW_FALSE);
  // The face is drawn into its own multisampled framebuffer object; the
  // window's default framebuffer only receives the resolved picture.
  glfwWindowHint(GLFW_SAMPLES, 0);
  glfwWindowHint(GLFW_DEPTH_BITS, 0);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);
  // A hidden window still needs a size; keep it small, it is never drawn to.
  const bool headless = options.mode == DisplayMode::kHeadless;
  GLFWwindow* window =
      glfwCreateWindow(headless ? 16 : options.width, headless ? 16 : options.height,
                       options.title.c_str(), nullptr, nullptr);
  if (window == nullptr) {
    const std::string reason = TakeLastError();
    if (g_live_contexts == 0) glfwTerminate();
    return Unavailable("no OpenGL 3.3 core context (" + reason + ")");
  }
  ++g_live_contexts;
  glfwMakeContextCurrent(window);
  glfwSetKeyCallback(window, OnKey);
  // A live window syncs to vertical blank so it does not spin a core;
  // headless contexts never present.
  glfwSwapInterval(options.mode == DisplayMode::kWindow ? 1 : 0);
  return std::unique_ptr<GlfwContext>(new GlfwContext(window, options.mode));
}

GlfwContext::~GlfwContext() {
  std::lock_guard<std::mutex> lock(g_mutex);
  glfwDestroyWindow(window_);
  if (--g_live_contexts == 0) glfwTerminate();
}

void GlfwContext::MakeCurrent() {
  if (glfwGetCurrentContext() != window_) glfwMakeContextCurrent(window_);
}

void GlfwContext::SetTitle(const std::string& title) {
  if (mode_ == DisplayMode::kWindow) glfwSetWindowTitle(window_, title.c_str());
}

void GlfwContext::SwapBuffers() {
  if (mode_ == DisplayMode::kWindow) glfwSwapBuffers(window_);
}

void GlfwContext::PollEvents() { glfwPollEvents(); }

bool GlfwContext::ShouldClose() const { return glfwWindowShouldClose(window_) != 0; }

void GlfwContext::FramebufferSize(int* width, int* height) const {
  glfwGetFramebufferSize(window_, width, height);
}

}  // namespace mimic
