#include "common/render/gl_face_pass.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <string>

#include <Eigen/LU>

#include "common/render/materials.h"

namespace mimic {
namespace {

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_albedo;
layout(location = 3) in vec2 a_specular;
layout(location = 4) in vec4 a_paint;
layout(location = 5) in vec4 a_wrinkle;
layout(location = 6) in float a_fissure;
layout(location = 7) in vec3 a_uvw;
layout(location = 8) in vec3 a_rest_normal;
layout(location = 9) in vec3 a_offset;
uniform mat4 u_model_view;
uniform mat4 u_projection;
uniform mat3 u_normal_matrix;
uniform float u_appearance;  // the person's share: 0 generic .. 1 (a cross-fade)
out vec3 v_position;
out vec3 v_normal;
out vec3 v_albedo;
out vec2 v_specular;
out vec4 v_paint;
out vec4 v_wrinkle;
out float v_fissure;
out vec3 v_uvw;
out vec3 v_rest_normal;
void main() {
  vec4 p = u_model_view * vec4(a_position + u_appearance * a_offset, 1.0);
  v_position = p.xyz;
  v_normal = u_normal_matrix * a_normal;
  v_albedo = a_albedo;
  v_specular = a_specular;
  v_paint = a_paint;
  v_wrinkle = a_wrinkle;
  v_fissure = a_fissure;
  v_uvw = vec3(a_uvw.xy, a_uvw.z * u_appearance);
  v_rest_normal = u_normal_matrix * a_rest_normal;
  gl_Position = u_projection * p;
}
)";

constexpr const char* kFragmentShader = R"(#version 330 core
in vec3 v_position;
in vec3 v_normal;
in vec3 v_albedo;
in vec2 v_specular;
in vec4 v_paint;
in vec4 v_wrinkle;
in float v_fissure;
in vec3 v_uvw;
in vec3 v_rest_normal;
out vec4 frag_colour;
// The person's face (face_texture.h): an sRGB texture (sampled as linear
// light), on when u_textured; the generic skin takes u_skin_tint.
uniform sampler2D u_texture;
uniform bool u_textured;
uniform vec3 u_skin_tint;
uniform float u_appearance;
// Looks painted in by the signed-distance fields (materials.h): albedo
// (linear) and specular strength, exponent.
uniform vec3 u_brow_albedo;
uniform vec2 u_brow_specular;
uniform vec3 u_lip_albedo;
uniform vec2 u_lip_specular;
uniform vec3 u_hair_albedo;
uniform vec2 u_hair_specular;
uniform vec3 u_socket_albedo;
uniform vec3 u_fissure_albedo;
uniform vec3 u_feather;  // brow, lip, hair half-widths in mm
const vec3 kLightDir[2] = vec3[2](normalize(vec3(-0.45, 0.55, 0.75)),
                                  normalize(vec3(0.75, 0.05, 0.55)));
const vec3 kLightColour[2] = vec3[2](vec3(1.00, 0.93, 0.84), vec3(0.30, 0.34, 0.42));
const vec3 kAmbient = vec3(0.10, 0.10, 0.11);
const float kWrap = 0.2;
// Wrinkles (FaceMesh::wrinkle). The sign of a depth d picks the kind: [0]
// for d > 0, [1] for d < 0.
// Lines (forehead [0], crow's feet [1]) are a height field over the skin,
// grooves kLinePeriod mm apart along the phase t, in mm (+ outward):
//   H = -|d| kLineDepth c^n,  c = (1 + cos(2 pi t / kLinePeriod)) / 2,
// n = 4 (forehead) or 8 (crow's feet, finer), shaded by tilting the normal
// (bump mapping), so each line is lit on the side facing the light and
// shadowed on the other, times a cavity term 1 - |d| kLineCavity c^n.
// Creases (nasolabial fold [0], infraorbital furrow [1]) at signed
// distance s (> 0 on the cheek side) darken the albedo by a cavity term
//   1 - |d| kCrease g,  g = exp(-(s / w)^2),  w = kCreaseIn (s < 0) or
// kCreaseOut, sharp toward the lip or lid and graded over the cheek. The
// fold is also a height field, a groove at the line and the cheek heaped
// beside it,
//   H = |d| (-kFoldGroove g + kFoldHeap exp(-((s - kFoldHeapAt) / kFoldHeapWidth)^2)),
// bump-shaded like the lines, so it is lit where the heap faces the light
// and shadowed in the groove: a fold, where a darkening alone read as a
// painted band (docs/face-model.md). The furrow is a thin cavity only.
const float kLinePeriod = 9.0;
const vec2 kLineDepth = vec2(1.0, 0.5);
const vec2 kLineCavity = vec2(0.3, 0.1);
const vec2 kCrease = vec2(0.7, 0.6);
const vec2 kCreaseIn = vec2(2.5, 1.5);
const vec2 kCreaseOut = vec2(7.0, 2.5);
const float kFoldGroove = 1.0;
const float kFoldHeap = 1.2;
const float kFoldHeapAt = 5.0;
const float kFoldHeapWidth = 3.5;
// The wrinkles' normal and albedo scale.
vec3 WrinkledNormal(vec3 n, out float albedo_scale) {
  // Screen derivatives first, in uniform control flow as GLSL requires;
  // the rest only where a wrinkle shows (most of the frame has none:
  // under llvmpipe the branches took face.render_ms's process CPU from
  // 11.3-12.8 to 10.3-10.5 ms per frame at load 7-9).
  vec3 dpdx = dFdx(v_position), dpdy = dFdy(v_position);
  float dtdx = dFdx(v_wrinkle.y), dtdy = dFdy(v_wrinkle.y);
  float dsdx = dFdx(v_wrinkle.w), dsdy = dFdy(v_wrinkle.w);
  albedo_scale = 1.0;
  float fold_slope = 0.0;  // dH/ds of the fold's height field
  if (v_wrinkle.z != 0.0) {
    int ci = v_wrinkle.z < 0.0 ? 1 : 0;
    float d = abs(v_wrinkle.z);
    float s = v_wrinkle.w;
    float w = s > 0.0 ? kCreaseOut[ci] : kCreaseIn[ci];
    float u = s / w;
    float g = exp(-u * u);
    albedo_scale = 1.0 - kCrease[ci] * d * g;
    if (ci == 0) {
      float r = (s - kFoldHeapAt) / kFoldHeapWidth;
      fold_slope = d * (kFoldGroove * 2.0 * u / w * g -
                        kFoldHeap * 2.0 * r / kFoldHeapWidth * exp(-r * r));
    }
  }
  // No line or fold here: the normal as it was, bit for bit, so the
  // neutral face renders exactly as without wrinkles.
  if (v_wrinkle.x == 0.0 && fold_slope == 0.0) return n;
  const float k = 6.2831853 / kLinePeriod;
  float a = k * v_wrinkle.y;
  float c = 0.5 + 0.5 * cos(a);
  float c3 = c * c * c;
  int li = v_wrinkle.x < 0.0 ? 1 : 0;
  float ld = abs(v_wrinkle.x);
  // dH/dt and the groove profile c^n.
  float line_slope = kLineDepth[li] * ld * k * sin(a) * (li == 0 ? 2.0 * c3 : 4.0 * c3 * c3 * c);
  float valley = li == 0 ? c3 * c : c3 * c3 * c * c;
  albedo_scale *= 1.0 - kLineCavity[li] * ld * valley;
  // Surface gradient of H (Mikkelsen, "Bump mapping unparametrized
  // surfaces on the GPU", 2010).
  vec3 r1 = cross(dpdy, n), r2 = cross(n, dpdx);
  float det = dot(dpdx, r1);
  float gx = line_slope * dtdx + fold_slope * dsdx, gy = line_slope * dtdy + fold_slope * dsdy;
  vec3 b = abs(det) * n - sign(det) * (gx * r1 + gy * r2);
  return dot(b, b) > 1e-20 ? normalize(b) : n;
}
// The diffuse light a surface of normal n receives (albedo 1).
vec3 Irradiance(vec3 n) {
  vec3 e = kAmbient;
  for (int i = 0; i < 2; ++i) {
    e += kLightColour[i] * max(0.0, (dot(n, kLightDir[i]) + kWrap) / (1.0 + kWrap));
  }
  return e;
}
void main() {
  vec3 albedo = u_textured ? mix(v_albedo, v_albedo * u_skin_tint, u_appearance) : v_albedo;
  vec2 specular = v_specular;
  float lip = smoothstep(-u_feather.y, u_feather.y, v_paint.y);
  albedo = mix(albedo, u_lip_albedo, lip);
  specular = mix(specular, u_lip_specular, lip);
  // Brow hair is not solid: let a little skin through.
  float brow = 0.92 * smoothstep(-u_feather.x, u_feather.x, v_paint.x);
  albedo = mix(albedo, u_brow_albedo, brow);
  specular = mix(specular, u_brow_specular, brow);
  float hair = smoothstep(-u_feather.z, u_feather.z, v_paint.z);
  albedo = mix(albedo, u_hair_albedo, hair);
  specular = mix(specular, u_hair_specular, hair);
  albedo = mix(albedo, u_socket_albedo, clamp(v_paint.w, 0.0, 1.0));
  albedo = mix(albedo, u_fissure_albedo, v_fissure);
  specular.x *= 1.0 - v_fissure;
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;
  float wrinkle_albedo;
  n = WrinkledNormal(n, wrinkle_albedo);
  albedo *= wrinkle_albedo;
  vec3 v = normalize(-v_position);
  vec3 c = kAmbient * albedo;
  for (int i = 0; i < 2; ++i) {
    vec3 l = kLightDir[i];
    float ndotl = dot(n, l);
    float diffuse = max(0.0, (ndotl + kWrap) / (1.0 + kWrap));
    float spec = 0.0;
    if (ndotl > 0.0) {
      vec3 h = normalize(l + v);
      spec = specular.x * pow(max(dot(n, h), 0.0), specular.y);
    }
    c += kLightColour[i] * (albedo * diffuse + vec3(spec));
  }
  if (u_textured && v_uvw.z > 0.0) {
    // The photo already holds the light that fell on the rest shape: a
    // textured point is lit only by how its light changed since (a lip
    // rolling, a cheek heaping), not a second time.
    vec3 rest_n = normalize(v_rest_normal);
    if (!gl_FrontFacing) rest_n = -rest_n;
    vec3 change = clamp(Irradiance(n) / max(Irradiance(rest_n), vec3(1e-3)), 0.3, 2.0);
    vec3 photo = texture(u_texture, v_uvw.xy).rgb * change * wrinkle_albedo;
    c = mix(c, photo, clamp(v_uvw.z, 0.0, 1.0));
  }
  // Linear light to sRGB (IEC 61966-2-1). The power segment
  // 1.055 c^(1/2.4) - 0.055 is fitted by square roots (within 0.25 of an
  // 8-bit step on (0.0031308, 1]): under llvmpipe three pow() per pixel
  // were ~15 % of the frame, square roots are single instructions.
  c = clamp(c, 0.0, 1.0);
  vec3 s1 = sqrt(c), s2 = sqrt(s1), s3 = sqrt(s2);
  vec3 lo = c * 12.92;
  vec3 hi = 0.662002687 * s1 + 0.684122060 * s2 - 0.323583601 * s3 - 0.0225411470 * c;
  frag_colour = vec4(mix(lo, hi, step(vec3(0.0031308), c)), 1.0);
}
)";

// A shader's or program's info log as one line (Status messages are one
// line). `get` is glGetShaderInfoLog or glGetProgramInfoLog.
template <typename GetLog>
std::string InfoLogLine(GLuint object, GetLog get) {
  char log[1024] = {0};
  get(object, sizeof(log) - 1, nullptr, log);
  std::string line(log);
  std::replace(line.begin(), line.end(), '\n', ' ');
  return line;
}

StatusOr<GLuint> CompileShader(GLenum type, const char* source) {
  GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    const std::string line = InfoLogLine(shader, glGetShaderInfoLog);
    glDeleteShader(shader);
    return Internal(std::string(type == GL_VERTEX_SHADER ? "vertex" : "fragment") +
                    " shader does not compile: " + line);
  }
  return shader;
}

Status GlErrorStatus(const char* what) {
  const GLenum e = glGetError();
  if (e == GL_NO_ERROR) return Status::Ok();
  while (glGetError() != GL_NO_ERROR) {
  }
  return Internal(std::string(what) + ": OpenGL error 0x" + [e] {
    char buf[16];
    std::snprintf(buf, sizeof(buf), "%04x", e);
    return std::string(buf);
  }());
}

// Triangles in the order they are drawn: first those only ever seen from
// outside, drawn with back faces culled (under llvmpipe the hidden far
// side of the head cost ~30 % of a frame's CPU), then the two-sided ones with culling off: the
// mouth interior and the eye-socket backing, seen from inside through the lips and the canthi, and
// the eyeballs (culling them changed ~30 edge pixels along each iris). Mesh order is kept within
// each group: it keeps llvmpipe's vertex cache warm (sorting front to back was measured slower).
std::vector<std::array<uint32_t, 3>> DrawOrder(const FaceMesh& mesh, size_t* one_sided_count) {
  auto two_sided = [&](const std::array<uint32_t, 3>& t) {
    for (uint32_t v : t) {
      const Material m = mesh.materials[v];
      if (m == Material::kMouthInterior || m == Material::kSclera || m == Material::kIris ||
          m == Material::kPupil) {
        return true;
      }
    }
    return false;
  };
  std::vector<std::array<uint32_t, 3>> order = mesh.triangles;
  const auto split = std::stable_partition(order.begin(), order.end(),
                                           [&](const auto& t) { return !two_sided(t); });
  *one_sided_count = static_cast<size_t>(split - order.begin());
  return order;
}

}  // namespace

StatusOr<std::unique_ptr<GlFacePass>> GlFacePass::Create(int width, int height, int samples) {
  if (width <= 0 || height <= 0 || width > 8192 || height > 8192) {
    return InvalidArgument("render size " + std::to_string(width) + "x" + std::to_string(height) +
                           " outside 1..8192");
  }
  std::unique_ptr<GlFacePass> pass(new GlFacePass());
  MIMIC_RETURN_IF_ERROR(pass->Init(width, height, std::max(1, samples)));
  return pass;
}

Status GlFacePass::Init(int width, int height, int samples) {
  width_ = width;
  height_ = height;
  if (epoxy_gl_version() < 33) {
    return Unavailable("OpenGL " + std::to_string(epoxy_gl_version() / 10) + "." +
                       std::to_string(epoxy_gl_version() % 10) + " found, 3.3 needed");
  }
  while (glGetError() != GL_NO_ERROR) {
  }

  MIMIC_ASSIGN_OR_RETURN(GLuint vs, CompileShader(GL_VERTEX_SHADER, kVertexShader));
  auto fs_or = CompileShader(GL_FRAGMENT_SHADER, kFragmentShader);
  if (!fs_or.ok()) {
    glDeleteShader(vs);
    return fs_or.status();
  }
  const GLuint fs = *fs_or;
  program_ = glCreateProgram();
  glAttachShader(program_, vs);
  glAttachShader(program_, fs);
  glLinkProgram(program_);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint linked = GL_FALSE;
  glGetProgramiv(program_, GL_LINK_STATUS, &linked);
  if (!linked) {
    return Internal("shader program does not link: " + InfoLogLine(program_, glGetProgramInfoLog));
  }
  u_model_view_ = glGetUniformLocation(program_, "u_model_view");
  u_projection_ = glGetUniformLocation(program_, "u_projection");
  u_normal_matrix_ = glGetUniformLocation(program_, "u_normal_matrix");
  u_textured_ = glGetUniformLocation(program_, "u_textured");
  u_skin_tint_ = glGetUniformLocation(program_, "u_skin_tint");
  u_appearance_ = glGetUniformLocation(program_, "u_appearance");
  {
    // The painted looks are constants of the program.
    glUseProgram(program_);
    auto set_look = [&](const char* albedo_name, const char* specular_name, Material m) {
      const MaterialLook& look = LookOf(m);
      const Eigen::Vector3f a = SrgbToLinear(look.albedo);
      glUniform3f(glGetUniformLocation(program_, albedo_name), a.x(), a.y(), a.z());
      glUniform2f(glGetUniformLocation(program_, specular_name), look.specular, look.shininess);
    };
    set_look("u_brow_albedo", "u_brow_specular", Material::kBrow);
    set_look("u_lip_albedo", "u_lip_specular", Material::kLip);
    set_look("u_hair_albedo", "u_hair_specular", Material::kHair);
    const Eigen::Vector3f socket = SrgbToLinear(kSocketColour);
    glUniform3f(glGetUniformLocation(program_, "u_socket_albedo"), socket.x(), socket.y(),
                socket.z());
    const Eigen::Vector3f fissure = SrgbToLinear(kFissureColour);
    glUniform3f(glGetUniformLocation(program_, "u_fissure_albedo"), fissure.x(), fissure.y(),
                fissure.z());
    glUniform3f(glGetUniformLocation(program_, "u_feather"), kBrowFeatherMm, kLipFeatherMm,
                kHairFeatherMm);
    glUniform1i(glGetUniformLocation(program_, "u_texture"), 0);
    glUniform1i(u_textured_, 0);
    glUseProgram(0);
  }

  glGenVertexArrays(1, &vao_);
  glBindVertexArray(vao_);
  GLuint buffers[6];
  glGenBuffers(6, buffers);
  position_buffer_ = buffers[0];
  normal_buffer_ = buffers[1];
  surface_buffer_ = buffers[2];
  index_buffer_ = buffers[3];
  wrinkle_buffer_ = buffers[4];
  texture_buffer_ = buffers[5];
  glBindBuffer(GL_ARRAY_BUFFER, position_buffer_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Eigen::Vector3f), nullptr);
  glBindBuffer(GL_ARRAY_BUFFER, normal_buffer_);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Eigen::Vector3f), nullptr);
  glBindBuffer(GL_ARRAY_BUFFER, surface_buffer_);
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, sizeof(SurfaceAttributes),
                        reinterpret_cast<void*>(offsetof(SurfaceAttributes, albedo)));
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(3, 2, GL_FLOAT, GL_FALSE, sizeof(SurfaceAttributes),
                        reinterpret_cast<void*>(offsetof(SurfaceAttributes, specular)));
  glEnableVertexAttribArray(4);
  glVertexAttribPointer(4, 4, GL_FLOAT, GL_FALSE, sizeof(SurfaceAttributes),
                        reinterpret_cast<void*>(offsetof(SurfaceAttributes, paint)));
  glEnableVertexAttribArray(6);
  glVertexAttribPointer(6, 1, GL_FLOAT, GL_FALSE, sizeof(SurfaceAttributes),
                        reinterpret_cast<void*>(offsetof(SurfaceAttributes, fissure)));
  glBindBuffer(GL_ARRAY_BUFFER, wrinkle_buffer_);
  glEnableVertexAttribArray(5);
  glVertexAttribPointer(5, 4, GL_FLOAT, GL_FALSE, sizeof(Eigen::Vector4f), nullptr);
  // Texture coordinates and rest normals: arrays only while a texture is
  // set (SetTexture); otherwise the constant (0, 0, 0), i.e. untextured.
  glBindBuffer(GL_ARRAY_BUFFER, texture_buffer_);
  glVertexAttribPointer(7, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(Eigen::Vector3f), nullptr);
  glVertexAttribPointer(8, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(Eigen::Vector3f),
                        reinterpret_cast<void*>(sizeof(Eigen::Vector3f)));
  glVertexAttribPointer(9, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(Eigen::Vector3f),
                        reinterpret_cast<void*>(2 * sizeof(Eigen::Vector3f)));
  glVertexAttrib3f(7, 0.0f, 0.0f, 0.0f);
  glVertexAttrib3f(8, 0.0f, 0.0f, 1.0f);
  glVertexAttrib3f(9, 0.0f, 0.0f, 0.0f);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, index_buffer_);
  glBindVertexArray(0);

  GLint max_samples = 1;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  samples_ = std::clamp(samples, 1, std::max(1, static_cast<int>(max_samples)));

  GLuint fbos[2], rbos[3];
  glGenFramebuffers(2, fbos);
  glGenRenderbuffers(3, rbos);
  draw_fbo_ = fbos[0];
  resolve_fbo_ = fbos[1];
  draw_colour_ = rbos[0];
  draw_depth_ = rbos[1];
  resolve_colour_ = rbos[2];
  const GLsizei draw_samples = samples_ > 1 ? samples_ : 0;
  glBindRenderbuffer(GL_RENDERBUFFER, draw_colour_);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, draw_samples, GL_RGBA8, width, height);
  glBindRenderbuffer(GL_RENDERBUFFER, draw_depth_);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, draw_samples, GL_DEPTH_COMPONENT24, width,
                                   height);
  glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, draw_colour_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, draw_depth_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    return Unavailable("the driver refuses a " + std::to_string(samples_) +
                       "-sample offscreen framebuffer");
  }
  glBindRenderbuffer(GL_RENDERBUFFER, resolve_colour_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_colour_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    return Unavailable("the driver refuses an offscreen resolve framebuffer");
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  return GlErrorStatus("creating the face pass");
}

GlFacePass::~GlFacePass() {
  const GLuint buffers[6] = {position_buffer_, normal_buffer_,  surface_buffer_,
                             index_buffer_,    wrinkle_buffer_, texture_buffer_};
  glDeleteBuffers(6, buffers);
  if (texture_ != 0) glDeleteTextures(1, &texture_);
  glDeleteVertexArrays(1, &vao_);
  const GLuint fbos[2] = {draw_fbo_, resolve_fbo_};
  glDeleteFramebuffers(2, fbos);
  const GLuint rbos[3] = {draw_colour_, draw_depth_, resolve_colour_};
  glDeleteRenderbuffers(3, rbos);
  glDeleteProgram(program_);
}

Status GlFacePass::Upload(const FaceMesh& mesh) {
  const size_t n = mesh.vertex_count();
  if (mesh.normals.size() != n || mesh.materials.size() != n) {
    return InvalidArgument("mesh has " + std::to_string(n) + " positions but " +
                           std::to_string(mesh.normals.size()) + " normals and " +
                           std::to_string(mesh.materials.size()) + " materials");
  }
  if (n > (size_t{1} << 31)) return InvalidArgument("mesh has too many vertices to draw");
  if (!mesh.wrinkle.empty() && mesh.wrinkle.size() != n) {
    return InvalidArgument("mesh has " + std::to_string(n) + " positions but " +
                           std::to_string(mesh.wrinkle.size()) + " wrinkle values");
  }
  const bool same_topology = n == vertex_count_ && mesh.triangles == triangles_ &&
                             mesh.materials == materials_ && mesh.paint == paint_ &&
                             mesh.wrinkle.empty() == wrinkle_empty_;
  if (!same_topology) {
    for (const auto& t : mesh.triangles) {
      if (t[0] >= n || t[1] >= n || t[2] >= n) {
        return InvalidArgument("mesh triangle names vertex " +
                               std::to_string(std::max({t[0], t[1], t[2]})) + " of " +
                               std::to_string(n));
      }
    }
    triangles_ = mesh.triangles;
    materials_ = mesh.materials;
    paint_ = mesh.paint;
    wrinkle_empty_ = mesh.wrinkle.empty();
    vertex_count_ = n;
    const std::vector<std::array<uint32_t, 3>> ordered = DrawOrder(mesh, &one_sided_count_);
    const std::vector<SurfaceAttributes> surface = MakeSurfaceAttributes(mesh);
    const GLsizeiptr vec_bytes = static_cast<GLsizeiptr>(n * sizeof(Eigen::Vector3f));
    glBindVertexArray(vao_);
    glBindBuffer(GL_ARRAY_BUFFER, position_buffer_);
    glBufferData(GL_ARRAY_BUFFER, vec_bytes, nullptr, GL_DYNAMIC_DRAW);
    glBindBuffer(GL_ARRAY_BUFFER, normal_buffer_);
    glBufferData(GL_ARRAY_BUFFER, vec_bytes, nullptr, GL_DYNAMIC_DRAW);
    glBindBuffer(GL_ARRAY_BUFFER, surface_buffer_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(surface.size() * sizeof(surface[0])),
                 surface.data(), GL_STATIC_DRAW);
    // Wrinkles change every frame when the mesh has them; without them the
    // buffer holds zeros (no wrinkle) until the topology changes.
    glBindBuffer(GL_ARRAY_BUFFER, wrinkle_buffer_);
    const std::vector<Eigen::Vector4f> none(mesh.wrinkle.empty() ? n : 0, Eigen::Vector4f::Zero());
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(n * sizeof(Eigen::Vector4f)),
                 mesh.wrinkle.empty() ? none.data() : nullptr, GL_DYNAMIC_DRAW);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(ordered.size() * sizeof(ordered[0])), ordered.data(),
                 GL_STATIC_DRAW);
    glBindVertexArray(0);
  }
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float));
  const GLsizeiptr vec_bytes = static_cast<GLsizeiptr>(n * sizeof(Eigen::Vector3f));
  glBindBuffer(GL_ARRAY_BUFFER, position_buffer_);
  glBufferSubData(GL_ARRAY_BUFFER, 0, vec_bytes, mesh.positions.data());
  glBindBuffer(GL_ARRAY_BUFFER, normal_buffer_);
  glBufferSubData(GL_ARRAY_BUFFER, 0, vec_bytes, mesh.normals.data());
  if (!mesh.wrinkle.empty()) {
    glBindBuffer(GL_ARRAY_BUFFER, wrinkle_buffer_);
    glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(n * sizeof(Eigen::Vector4f)),
                    mesh.wrinkle.data());
  }
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  return GlErrorStatus("uploading the mesh");
}

Status GlFacePass::Draw(const ViewTransform& view) {
  const Rgb bg = kBackground;
  glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo_);
  glViewport(0, 0, width_, height_);
  // The clear colour is in sRGB already: the framebuffer holds encoded values.
  glClearColor(bg.r / 255.0f, bg.g / 255.0f, bg.b / 255.0f, 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  if (samples_ > 1) glEnable(GL_MULTISAMPLE);
  if (!triangles_.empty()) {
    const Eigen::Matrix4f model_view = view.view * view.model;
    // Normals transform by the inverse transpose (uniform scale keeps it
    // a rotation times a scalar, but stay general).
    const Eigen::Matrix3f normal_matrix = model_view.block<3, 3>(0, 0).inverse().transpose();
    glUseProgram(program_);
    glUniformMatrix4fv(u_model_view_, 1, GL_FALSE, model_view.data());
    glUniformMatrix4fv(u_projection_, 1, GL_FALSE, view.projection.data());
    glUniformMatrix3fv(u_normal_matrix_, 1, GL_FALSE, normal_matrix.data());
    // A texture made for a mesh of another vertex count is not drawn: its
    // coordinates would be noise. (Every conformation has the same
    // topology: the caller pairs a texture with its own conformation.)
    const bool textured = texture_vertices_ != 0 && texture_vertices_ == vertex_count_;
    glUniform1i(u_textured_, textured ? 1 : 0);
    glUniform1f(u_appearance_, textured ? texture_weight_ : 0.0f);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, textured ? texture_ : 0);
    glBindVertexArray(vao_);
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glFrontFace(GL_CCW);
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(one_sided_count_ * 3), GL_UNSIGNED_INT,
                   nullptr);
    glDisable(GL_CULL_FACE);
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>((triangles_.size() - one_sided_count_) * 3),
                   GL_UNSIGNED_INT,
                   reinterpret_cast<void*>(one_sided_count_ * sizeof(triangles_[0])));
    glBindVertexArray(0);
    glUseProgram(0);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  return GlErrorStatus("drawing the face");
}

void GlFacePass::SetTextureWeight(float weight) {
  texture_weight_ = std::clamp(weight, 0.0f, 1.0f);
}

Status GlFacePass::SetTexture(const FaceTexture& texture) {
  if (texture.empty()) {
    texture_vertices_ = 0;
    glBindVertexArray(vao_);
    glDisableVertexAttribArray(7);
    glDisableVertexAttribArray(8);
    glDisableVertexAttribArray(9);
    glBindVertexArray(0);
    return GlErrorStatus("removing the face texture");
  }
  const size_t n = texture.uvw.size();
  if (texture.rest_normal.size() != n || n == 0 ||
      (!texture.offset.empty() && texture.offset.size() != n)) {
    return InvalidArgument("face texture has " + std::to_string(n) + " coordinates but " +
                           std::to_string(texture.rest_normal.size()) + " rest normals and " +
                           std::to_string(texture.offset.size()) + " offsets");
  }
  if (texture.image.width <= 0 || texture.image.height <= 0 ||
      texture.image.bytes.size() !=
          static_cast<size_t>(texture.image.width) * texture.image.height * 3) {
    return InvalidArgument("face texture image is malformed");
  }
  std::vector<Eigen::Vector3f> interleaved(3 * n);
  for (size_t i = 0; i < n; ++i) {
    interleaved[3 * i] = texture.uvw[i];
    interleaved[3 * i + 1] = texture.rest_normal[i];
    interleaved[3 * i + 2] = texture.offset.empty() ? Eigen::Vector3f::Zero() : texture.offset[i];
  }
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, texture_buffer_);
  glBufferData(GL_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(interleaved.size() * sizeof(Eigen::Vector3f)),
               interleaved.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(7);
  glEnableVertexAttribArray(8);
  glEnableVertexAttribArray(9);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glBindVertexArray(0);
  if (texture_ == 0) glGenTextures(1, &texture_);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  // Rows top first: texture coordinate v = 0 is the picture's top row.
  glTexImage2D(GL_TEXTURE_2D, 0, GL_SRGB8, texture.image.width, texture.image.height, 0, GL_RGB,
               GL_UNSIGNED_BYTE, texture.image.bytes.data());
  glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glBindTexture(GL_TEXTURE_2D, 0);
  // The generic skin's albedo scaled toward the person's mean skin colour.
  const Eigen::Vector3f generic = SrgbToLinear(LookOf(Material::kSkin).albedo);
  const Eigen::Vector3f person = SrgbToLinear(texture.skin);
  Eigen::Vector3f tint = Eigen::Vector3f::Ones();
  if (person.maxCoeff() > 0) tint = person.cwiseQuotient(generic.cwiseMax(1e-3f));
  glUseProgram(program_);
  glUniform3f(u_skin_tint_, tint.x(), tint.y(), tint.z());
  glUseProgram(0);
  texture_vertices_ = n;
  return GlErrorStatus("uploading the face texture");
}

void GlFacePass::Resolve() {
  if (samples_ <= 1) return;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, draw_fbo_);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
  glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

StatusOr<RgbImage> GlFacePass::ReadBack() {
  Resolve();
  glBindFramebuffer(GL_READ_FRAMEBUFFER, samples_ > 1 ? resolve_fbo_ : draw_fbo_);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  // RGBA is the format drivers read back without a conversion pass.
  readback_.resize(static_cast<size_t>(width_) * height_ * 4);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, readback_.data());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  MIMIC_RETURN_IF_ERROR(GlErrorStatus("reading the frame back"));
  RgbImage image(width_, height_);
  for (int y = 0; y < height_; ++y) {
    // GL rows start at the bottom.
    const uint8_t* src = &readback_[static_cast<size_t>(height_ - 1 - y) * width_ * 4];
    uint8_t* dst = &image.bytes[image.offset(0, y)];
    for (int x = 0; x < width_; ++x) {
      dst[3 * x] = src[4 * x];
      dst[3 * x + 1] = src[4 * x + 1];
      dst[3 * x + 2] = src[4 * x + 2];
    }
  }
  return image;
}

void GlFacePass::BlitToDefault(int framebuffer_width, int framebuffer_height) {
  Resolve();
  glBindFramebuffer(GL_READ_FRAMEBUFFER, samples_ > 1 ? resolve_fbo_ : draw_fbo_);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  glBlitFramebuffer(0, 0, width_, height_, 0, 0, framebuffer_width, framebuffer_height,
                    GL_COLOR_BUFFER_BIT, GL_LINEAR);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

}  // namespace mimic
