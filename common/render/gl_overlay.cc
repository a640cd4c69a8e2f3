#include "common/render/gl_overlay.h"

#include <epoxy/gl.h>

#include <string>

namespace mimic {
namespace {

// The quad comes from gl_VertexID (no vertex buffer): u_rect is the
// image's rectangle in normalised device coordinates (x0, y0, x1, y1).
constexpr const char* kVertex = R"(#version 330 core
uniform vec4 u_rect;
out vec2 v_uv;
void main() {
  vec2 corner = vec2(float(gl_VertexID & 1), float(gl_VertexID >> 1));
  v_uv = vec2(corner.x, 1.0 - corner.y);
  gl_Position = vec4(mix(u_rect.xy, u_rect.zw, corner), 0.0, 1.0);
}
)";

constexpr const char* kFragment = R"(#version 330 core
uniform sampler2D u_image;
in vec2 v_uv;
out vec4 frag_colour;
void main() { frag_colour = texture(u_image, v_uv); }
)";

StatusOr<GLuint> Compile(GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[512] = {};
    glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
    glDeleteShader(shader);
    return Internal(std::string("overlay shader: ") + log);
  }
  return shader;
}

}  // namespace

StatusOr<std::unique_ptr<GlOverlay>> GlOverlay::Create() {
  std::unique_ptr<GlOverlay> o(new GlOverlay());
  MIMIC_ASSIGN_OR_RETURN(GLuint vs, Compile(GL_VERTEX_SHADER, kVertex));
  auto fs = Compile(GL_FRAGMENT_SHADER, kFragment);
  if (!fs.ok()) {
    glDeleteShader(vs);
    return fs.status();
  }
  o->program_ = glCreateProgram();
  glAttachShader(o->program_, vs);
  glAttachShader(o->program_, *fs);
  glLinkProgram(o->program_);
  glDeleteShader(vs);
  glDeleteShader(*fs);
  GLint linked = 0;
  glGetProgramiv(o->program_, GL_LINK_STATUS, &linked);
  if (!linked) return Internal("overlay shaders do not link");
  o->rect_location_ = glGetUniformLocation(o->program_, "u_rect");
  o->sampler_location_ = glGetUniformLocation(o->program_, "u_image");
  glGenVertexArrays(1, &o->vao_);
  glGenTextures(1, &o->texture_);
  glBindTexture(GL_TEXTURE_2D, o->texture_);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  if (glGetError() != GL_NO_ERROR) return Internal("overlay: OpenGL error at set-up");
  return o;
}

GlOverlay::~GlOverlay() {
  if (texture_) glDeleteTextures(1, &texture_);
  if (vao_) glDeleteVertexArrays(1, &vao_);
  if (program_) glDeleteProgram(program_);
}

void GlOverlay::Set(const RgbaImage& image, int x, int y) {
  width_ = image.empty() ? 0 : image.width;
  height_ = image.empty() ? 0 : image.height;
  x_ = x, y_ = y;
  if (empty()) return;
  glBindTexture(GL_TEXTURE_2D, texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  // Row 0 of the image is its top: v_uv's v = 0 is sampled at the quad's top.
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width_, height_, 0, GL_RGBA, GL_UNSIGNED_BYTE,
               image.bytes.data());
}

void GlOverlay::Draw(int fb_width, int fb_height) {
  if (empty() || fb_width <= 0 || fb_height <= 0) return;
  glViewport(0, 0, fb_width, fb_height);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glUseProgram(program_);
  const float x0 = 2.0f * x_ / fb_width - 1.0f, x1 = 2.0f * (x_ + width_) / fb_width - 1.0f;
  const float y0 = 1.0f - 2.0f * (y_ + height_) / fb_height, y1 = 1.0f - 2.0f * y_ / fb_height;
  glUniform4f(rect_location_, x0, y0, x1, y1);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glUniform1i(sampler_location_, 0);
  glBindVertexArray(vao_);
  glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  glBindVertexArray(0);
  glUseProgram(0);
  glDisable(GL_BLEND);
}

}  // namespace mimic
