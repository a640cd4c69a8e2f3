#include "common/appearance/appearance.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>

#include "proto/mimic/profile.pb.h"

namespace mimic {
namespace {

constexpr float kMinConformation = 0.8f, kMaxConformation = 1.2f;
constexpr float kMaxAngle = 1.0f;
constexpr float kMaxScale = 50.0f;
constexpr float kMaxPosition = 4096.0f;
constexpr float kMaxWarpOffset = 64.0f;
constexpr float kMinSigma = 1.0f, kMaxSigma = 512.0f;
// The warp's ridge, relative to the kernel's unit diagonal: enough that two
// close anchors with different offsets do not fold the texture.
constexpr double kWarpRidge = 0.05;

// The face's oval on the head (mm, head frame): from above the brows to
// under the chin, cheek to cheek; the texture fades out over its outer
// fifth.
constexpr float kOvalCentreY = -28.0f, kOvalHalfWidth = 66.0f, kOvalHalfHeight = 92.0f;
constexpr float kOvalFadeFrom = 0.8f;
// Facing: the rotated rest normal's z from which the camera saw the
// surface well, and where the texture is gone.
constexpr float kFacingFull = 0.5f, kFacingNone = 0.25f;
constexpr float kBorderPx = 4.0f, kBorderFadePx = 6.0f;
// Depths (head frame z, mm) over which the warp's offsets fade in: none at
// the back of the skull, whole from just behind the eyeballs' centres
// forward (the teeth and the mouth's inside included).
constexpr float kOffsetNoneZ = -60.0f, kOffsetFullZ = -20.0f;
// The mouth keeps the model's own geometry (the texture's warp still puts
// the person's lips on it): moved onto the person's lips, the lips left
// the mouth's inside behind and the drawn mouth barely opened
// (docs/appearance.md). Full offset above the nose's base, none from the
// upper lip down (head frame, mm).
constexpr float kOffsetMouthNoneY = -52.0f, kOffsetMouthFullY = -40.0f;

// Each eye moves as one part: its eyeball takes the warp's offset at the
// eye's centre, and every vertex within this many eyeball radii of the
// centre (x, and y above and below: the lids' kinematic vertices and the
// socket they close in, kSocketHalfWidth and kSocketHalfHeight* of
// face_builder.h over the eyeball's 12.5 mm) that offset's height and
// depth, fading to its own over kEyeRigidFrom–kEyeRigidTo of them; across,
// the lids keep their own, so the fissure's ends still go to the person's
// eye corners. With each vertex's own offset the upper lid's margin moved
// apart from the lower's wherever the person's fissure is taller or
// shorter than the model's, and the shut lids no longer met over the
// eyeball (docs/appearance.md, "Drawing it").
constexpr float kEyeRigidHalfWidth = 1.48f, kEyeRigidHalfHeightUp = 0.88f,
                kEyeRigidHalfHeightDown = 0.76f;
constexpr float kEyeRigidFrom = 1.0f, kEyeRigidTo = 1.4f;

float Smoothstep(float a, float b, float x) {
  const float t = std::clamp((x - a) / (b - a), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

bool Finite(float v) { return std::isfinite(v); }

Eigen::Matrix3f Rotation(const TextureProjection& p) {
  return (Eigen::AngleAxisf(-p.roll, Eigen::Vector3f::UnitZ()) *
          Eigen::AngleAxisf(p.yaw, Eigen::Vector3f::UnitY()) *
          Eigen::AngleAxisf(p.pitch, Eigen::Vector3f::UnitX()))
      .toRotationMatrix();
}

// The warp's coefficients c_k (header comment), one row per anchor.
Eigen::MatrixX2d WarpCoefficients(const TextureProjection& p) {
  const int n = static_cast<int>(p.warp_anchor.size());
  Eigen::MatrixXd k(n, n);
  Eigen::MatrixX2d o(n, 2);
  const double inv = 1.0 / (2.0 * p.warp_sigma_px * p.warp_sigma_px);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      k(i, j) = std::exp(-(p.warp_anchor[i] - p.warp_anchor[j]).cast<double>().squaredNorm() * inv);
    }
    k(i, i) += kWarpRidge;
    o.row(i) = p.warp_offset[i].cast<double>().transpose();
  }
  if (n == 0) return o;
  return k.ldlt().solve(o);
}

Eigen::Vector2f Warped(const TextureProjection& p, const Eigen::MatrixX2d& c,
                       const Eigen::Vector2f& x) {
  const double inv = 1.0 / (2.0 * p.warp_sigma_px * p.warp_sigma_px);
  Eigen::Vector2d w = Eigen::Vector2d::Zero();
  for (size_t k = 0; k < p.warp_anchor.size(); ++k) {
    w += c.row(static_cast<int>(k)).transpose() *
         std::exp(-(x - p.warp_anchor[k]).cast<double>().squaredNorm() * inv);
  }
  return x + w.cast<float>();
}

Eigen::Vector2f Unwarped(const TextureProjection& p, const Eigen::Vector3f& v) {
  const Eigen::Vector3f r = Rotation(p) * v;
  return p.scale_px_per_mm * Eigen::Vector2f(r.x(), -r.y()) + p.offset_px;
}

// Signed distance from x to the closed polygon's boundary, > 0 inside.
float OutlineDistance(const std::vector<Eigen::Vector2f>& poly, const Eigen::Vector2f& x) {
  bool inside = false;
  float d2 = std::numeric_limits<float>::max();
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Eigen::Vector2f& a = poly[j];
    const Eigen::Vector2f& b = poly[i];
    if ((b.y() > x.y()) != (a.y() > x.y()) &&
        x.x() < (a.x() - b.x()) * (x.y() - b.y()) / (a.y() - b.y()) + b.x()) {
      inside = !inside;
    }
    const Eigen::Vector2f ab = a - b;
    const float t = std::clamp((x - b).dot(ab) / std::max(ab.squaredNorm(), 1e-12f), 0.0f, 1.0f);
    d2 = std::min(d2, (x - (b + t * ab)).squaredNorm());
  }
  const float d = std::sqrt(d2);
  return inside ? d : -d;
}

float SrgbToLinear(uint8_t c) {
  const float v = c / 255.0f;
  return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

uint8_t LinearToSrgb(float v) {
  v = std::clamp(v, 0.0f, 1.0f);
  const float s = v <= 0.0031308f ? v * 12.92f : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
  return static_cast<uint8_t>(std::lround(s * 255.0f));
}

}  // namespace

Status ValidateAppearance(const Appearance& a) {
  if (a.jpeg.empty()) return Corrupt("appearance: no texture");
  if (a.jpeg.size() > kAppearanceMaxJpegBytes) {
    return Corrupt("appearance: texture of " + std::to_string(a.jpeg.size()) +
                   " bytes, over the limit of " + std::to_string(kAppearanceMaxJpegBytes));
  }
  for (int side : {a.texture_width, a.texture_height}) {
    if (side < kAppearanceMinTextureSide || side > kAppearanceMaxTextureSide) {
      return Corrupt("appearance: texture " + std::to_string(a.texture_width) + "x" +
                     std::to_string(a.texture_height) + " outside " +
                     std::to_string(kAppearanceMinTextureSide) + ".." +
                     std::to_string(kAppearanceMaxTextureSide) + " a side");
    }
  }
  const Conformation& c = a.conformation;
  for (float Conformation::*param : kConformationParams) {
    const float v = c.*param;
    if (!Finite(v) || v < kMinConformation || v > kMaxConformation) {
      return Corrupt("appearance: a shape parameter outside [0.8, 1.2]");
    }
  }
  const TextureProjection& p = a.projection;
  for (float v : {p.roll, p.yaw, p.pitch}) {
    if (!Finite(v) || std::abs(v) > kMaxAngle) {
      return Corrupt("appearance: a projection angle outside ±1 rad");
    }
  }
  if (!Finite(p.scale_px_per_mm) || p.scale_px_per_mm <= 0 || p.scale_px_per_mm > kMaxScale) {
    return Corrupt("appearance: projection scale outside (0, 50] px/mm");
  }
  if (!p.offset_px.allFinite() || p.offset_px.cwiseAbs().maxCoeff() > kMaxPosition) {
    return Corrupt("appearance: projection offset outside ±4096 px");
  }
  if (p.warp_anchor.size() != p.warp_offset.size() ||
      p.warp_anchor.size() > static_cast<size_t>(kAppearanceMaxAnchors)) {
    return Corrupt("appearance: warp needs one offset per anchor, at most 68");
  }
  for (size_t k = 0; k < p.warp_anchor.size(); ++k) {
    if (!p.warp_anchor[k].allFinite() || p.warp_anchor[k].cwiseAbs().maxCoeff() > kMaxPosition ||
        !p.warp_offset[k].allFinite() || p.warp_offset[k].norm() > kMaxWarpOffset) {
      return Corrupt("appearance: a warp anchor outside ±4096 px or offset over 64 px");
    }
  }
  if (!Finite(p.warp_sigma_px) || p.warp_sigma_px < kMinSigma || p.warp_sigma_px > kMaxSigma) {
    return Corrupt("appearance: warp radius outside [1, 512] px");
  }
  if (p.outline.size() > static_cast<size_t>(kAppearanceMaxOutline) || p.outline.size() == 1 ||
      p.outline.size() == 2) {
    return Corrupt("appearance: an outline needs 3 to 64 points");
  }
  for (const Eigen::Vector2f& v : p.outline) {
    if (!v.allFinite() || v.cwiseAbs().maxCoeff() > kMaxPosition) {
      return Corrupt("appearance: an outline point outside ±4096 px");
    }
  }
  if (!Finite(p.outline_fade_px) || p.outline_fade_px < 0.5f || p.outline_fade_px > 256.0f) {
    return Corrupt("appearance: outline fade outside [0.5, 256] px");
  }
  if (a.source != AppearanceSource::kCamera && a.source != AppearanceSource::kPicture) {
    return Corrupt("appearance: unknown source");
  }
  return Status::Ok();
}

void ToProto(const Appearance& a, profile::Appearance* out) {
  out->Clear();
  out->set_version(1);
  profile::FaceConformation* c = out->mutable_conformation();
  c->set_face_width(a.conformation.face_width);
  c->set_eye_spacing(a.conformation.eye_spacing);
  c->set_nose_length(a.conformation.nose_length);
  c->set_mouth_width(a.conformation.mouth_width);
  c->set_jaw_size(a.conformation.jaw_size);
  c->set_face_height(a.conformation.face_height);
  c->set_jaw_width(a.conformation.jaw_width);
  c->set_nose_width(a.conformation.nose_width);
  c->set_eye_size(a.conformation.eye_size);
  c->set_lip_thickness(a.conformation.lip_thickness);
  c->set_brow_height(a.conformation.brow_height);
  profile::TextureProjection* p = out->mutable_projection();
  const TextureProjection& q = a.projection;
  p->set_roll(q.roll);
  p->set_yaw(q.yaw);
  p->set_pitch(q.pitch);
  p->set_scale_px_per_mm(q.scale_px_per_mm);
  p->set_offset_x(q.offset_px.x());
  p->set_offset_y(q.offset_px.y());
  for (size_t k = 0; k < q.warp_anchor.size(); ++k) {
    p->add_warp_anchor(q.warp_anchor[k].x());
    p->add_warp_anchor(q.warp_anchor[k].y());
    p->add_warp_offset(q.warp_offset[k].x());
    p->add_warp_offset(q.warp_offset[k].y());
  }
  p->set_warp_sigma_px(q.warp_sigma_px);
  for (const Eigen::Vector2f& v : q.outline) {
    p->add_outline(v.x());
    p->add_outline(v.y());
  }
  p->set_outline_fade_px(q.outline_fade_px);
  out->set_texture_jpeg(a.jpeg.data(), a.jpeg.size());
  out->set_texture_width(static_cast<uint32_t>(a.texture_width));
  out->set_texture_height(static_cast<uint32_t>(a.texture_height));
  out->set_source_frame(a.source_frame);
  out->set_source(static_cast<profile::AppearanceSource>(a.source));
}

StatusOr<Appearance> FromProto(const profile::Appearance& in) {
  if (in.version() != 1) {
    return Unsupported("appearance: version " + std::to_string(in.version()) + ", 1 supported");
  }
  const profile::TextureProjection& p = in.projection();
  if (p.warp_anchor_size() != p.warp_offset_size() || p.warp_anchor_size() % 2 != 0 ||
      p.warp_anchor_size() > 2 * kAppearanceMaxAnchors) {
    return Corrupt("appearance: warp needs one offset per anchor, at most 68");
  }
  if (in.texture_jpeg().size() > kAppearanceMaxJpegBytes) {
    return Corrupt("appearance: texture of " + std::to_string(in.texture_jpeg().size()) +
                   " bytes, over the limit of " + std::to_string(kAppearanceMaxJpegBytes));
  }
  Appearance a;
  const profile::FaceConformation& c = in.conformation();
  // The parameters added after the first five are absent (0) in older
  // appearances: those heads keep the default there.
  auto added = [](float v) { return v == 0.0f ? 1.0f : v; };
  a.conformation = {c.face_width(),           c.eye_spacing(),       c.nose_length(),
                    c.mouth_width(),          c.jaw_size(),          added(c.face_height()),
                    added(c.jaw_width()),     added(c.nose_width()), added(c.eye_size()),
                    added(c.lip_thickness()), added(c.brow_height())};
  a.projection.roll = p.roll();
  a.projection.yaw = p.yaw();
  a.projection.pitch = p.pitch();
  a.projection.scale_px_per_mm = p.scale_px_per_mm();
  a.projection.offset_px = {p.offset_x(), p.offset_y()};
  for (int k = 0; k < p.warp_anchor_size(); k += 2) {
    a.projection.warp_anchor.emplace_back(p.warp_anchor(k), p.warp_anchor(k + 1));
    a.projection.warp_offset.emplace_back(p.warp_offset(k), p.warp_offset(k + 1));
  }
  a.projection.warp_sigma_px = p.warp_sigma_px();
  if (p.outline_size() % 2 != 0 || p.outline_size() > 2 * kAppearanceMaxOutline) {
    return Corrupt("appearance: an outline needs 3 to 64 points");
  }
  for (int k = 0; k < p.outline_size(); k += 2) {
    a.projection.outline.emplace_back(p.outline(k), p.outline(k + 1));
  }
  a.projection.outline_fade_px = p.outline_fade_px();
  a.jpeg.assign(in.texture_jpeg().begin(), in.texture_jpeg().end());
  a.texture_width = static_cast<int>(std::min<uint32_t>(in.texture_width(), 1u << 20));
  a.texture_height = static_cast<int>(std::min<uint32_t>(in.texture_height(), 1u << 20));
  a.source_frame = in.source_frame();
  a.source = static_cast<AppearanceSource>(in.source());
  MIMIC_RETURN_IF_ERROR(ValidateAppearance(a));
  return a;
}

std::string SerializeAppearance(const Appearance& a) {
  profile::Appearance p;
  ToProto(a, &p);
  return p.SerializeAsString();
}

StatusOr<Appearance> ParseAppearance(const std::string& bytes) {
  if (bytes.size() > kAppearanceMaxBytes) {
    return Corrupt("appearance: " + std::to_string(bytes.size()) + " bytes, over the limit of " +
                   std::to_string(kAppearanceMaxBytes));
  }
  profile::Appearance p;
  if (!p.ParseFromString(bytes)) return Corrupt("appearance: bytes do not parse");
  return FromProto(p);
}

StatusOr<RgbImage> DecodeTexture(const Appearance& a) {
  MIMIC_RETURN_IF_ERROR(ValidateAppearance(a));
  const cv::Mat raw(1, static_cast<int>(a.jpeg.size()), CV_8UC1,
                    const_cast<uint8_t*>(a.jpeg.data()));
  cv::Mat bgr;
  try {
    bgr = cv::imdecode(raw, cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
    bgr.release();
  }
  if (bgr.empty() || bgr.type() != CV_8UC3) return Corrupt("appearance: texture does not decode");
  if (bgr.cols != a.texture_width || bgr.rows != a.texture_height) {
    return Corrupt("appearance: texture decodes to " + std::to_string(bgr.cols) + "x" +
                   std::to_string(bgr.rows) + ", stated " + std::to_string(a.texture_width) + "x" +
                   std::to_string(a.texture_height));
  }
  RgbImage image(bgr.cols, bgr.rows);
  for (int y = 0; y < bgr.rows; ++y) {
    const uint8_t* src = bgr.ptr<uint8_t>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      image.set(x, y, Rgb{src[3 * x + 2], src[3 * x + 1], src[3 * x]});
    }
  }
  return image;
}

Eigen::Vector2f ProjectToTexture(const TextureProjection& projection, const Eigen::Vector3f& p) {
  return Warped(projection, WarpCoefficients(projection), Unwarped(projection, p));
}

float FaceSeenWeight(const Conformation& c, const TextureProjection& projection,
                     const Eigen::Vector3f& p, const Eigen::Vector3f& n, Material m) {
  // Not the eyes: the person's own eyes on the eyeballs (the lids' lashes
  // and crease with them) made a shut far eye read open (docs/appearance.md).
  // Nor the teeth and the mouth's inside, never seen at neutral.
  if (m != Material::kSkin && m != Material::kLip && m != Material::kBrow &&
      m != Material::kEyelid && m != Material::kHair) {
    return 0;
  }
  const float facing = Smoothstep(kFacingNone, kFacingFull, (Rotation(projection) * n).z());
  const float ox = p.x() / (kOvalHalfWidth * c.face_width);
  const float oy = (p.y() - kOvalCentreY) / kOvalHalfHeight;
  return facing * (1.0f - Smoothstep(kOvalFadeFrom, 1.0f, std::sqrt(ox * ox + oy * oy)));
}

StatusOr<FaceTexture> MakeFaceTexture(const Appearance& a, const FaceMesh& rest) {
  MIMIC_ASSIGN_OR_RETURN(RgbImage image, DecodeTexture(a));
  const size_t n = rest.vertex_count();
  if (rest.normals.size() != n || rest.materials.size() != n) {
    return InvalidArgument("appearance: the rest mesh's arrays disagree in length");
  }
  const TextureProjection& p = a.projection;
  const Eigen::MatrixX2d c = WarpCoefficients(p);
  const float w = static_cast<float>(a.texture_width), h = static_cast<float>(a.texture_height);
  FaceTexture t;
  t.uvw.resize(n);
  t.rest_normal = rest.normals;
  t.offset.resize(n);
  const Eigen::Matrix3f r = Rotation(p);
  // The eyes' centres and radii (rest mesh, mm): the eyeball's vertices on
  // each side of the midline ([0] the +x eye).
  Eigen::Vector3f eye_centre[2] = {Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero()};
  float eye_radius[2] = {0, 0};
  {
    int count[2] = {0, 0};
    auto eyeball = [&](size_t i) {
      const Material m = rest.materials[i];
      return m == Material::kSclera || m == Material::kIris || m == Material::kPupil;
    };
    for (size_t i = 0; i < n; ++i) {
      if (!eyeball(i)) continue;
      const int e = rest.positions[i].x() > 0 ? 0 : 1;
      eye_centre[e] += rest.positions[i];
      ++count[e];
    }
    for (int e = 0; e < 2; ++e) eye_centre[e] /= static_cast<float>(std::max(count[e], 1));
    for (size_t i = 0; i < n; ++i) {
      if (!eyeball(i)) continue;
      const int e = rest.positions[i].x() > 0 ? 0 : 1;
      eye_radius[e] = std::max(eye_radius[e], (rest.positions[i] - eye_centre[e]).norm());
    }
  }
  // The offset the warp gives a rest point (mm, head frame), before the
  // fades below.
  auto warp_offset = [&](const Eigen::Vector3f& v) -> Eigen::Vector3f {
    const Eigen::Vector2f plain = Unwarped(p, v);
    const Eigen::Vector2f moved = (Warped(p, c, plain) - plain) / p.scale_px_per_mm;
    return r.transpose() * Eigen::Vector3f(moved.x(), -moved.y(), 0.0f);
  };
  const Eigen::Vector3f eye_offset[2] = {warp_offset(eye_centre[0]), warp_offset(eye_centre[1])};
  Eigen::Vector3d skin_sum = Eigen::Vector3d::Zero();
  double skin_weight = 0;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f& v = rest.positions[i];
    const Eigen::Vector2f uv = Warped(p, c, Unwarped(p, v));
    const Material m = rest.materials[i];
    float weight = FaceSeenWeight(a.conformation, p, v, rest.normals[i], m);
    if (weight > 0) {
      const float border = std::min({uv.x(), uv.y(), w - uv.x(), h - uv.y()});
      weight *= Smoothstep(kBorderPx, kBorderPx + kBorderFadePx, border);
      if (!p.outline.empty()) {
        weight *= Smoothstep(0.0f, p.outline_fade_px, OutlineDistance(p.outline, uv));
      }
    }
    t.uvw[i] = {uv.x() / w, uv.y() / h, weight};
    // The warp moved this vertex's sample by (uv − plain) texture px: the
    // vertex moves there too (unprojected, in the image plane), so the
    // person's eyes and lips and the head's own lids, eyeballs and slit
    // stay together. The back of the head, behind the face, stays.
    const Eigen::Vector2f moved = (uv - Unwarped(p, v)) / p.scale_px_per_mm;
    Eigen::Vector3f offset = r.transpose() * Eigen::Vector3f(moved.x(), -moved.y(), 0.0f);
    for (int e = 0; e < 2; ++e) {
      if (eye_radius[e] <= 0) continue;
      const Eigen::Vector3f d = (v - eye_centre[e]) / eye_radius[e];
      const float rho =
          std::hypot(d.x() / kEyeRigidHalfWidth,
                     d.y() / (d.y() > 0 ? kEyeRigidHalfHeightUp : kEyeRigidHalfHeightDown));
      // The eyeball whole; around it, in front of its back only (the head
      // behind keeps its own).
      const bool ball = (m == Material::kSclera || m == Material::kIris || m == Material::kPupil) &&
                        (v.x() > 0) == (e == 0);
      const float rigid = ball            ? 1.0f
                          : d.z() > -1.0f ? 1.0f - Smoothstep(kEyeRigidFrom, kEyeRigidTo, rho)
                                          : 0.0f;
      if (rigid <= 0) continue;
      if (ball) {
        offset += rigid * (eye_offset[e] - offset);
      } else {
        offset.y() += rigid * (eye_offset[e].y() - offset.y());
        offset.z() += rigid * (eye_offset[e].z() - offset.z());
      }
    }
    t.offset[i] = Smoothstep(kOffsetMouthNoneY, kOffsetMouthFullY, v.y()) *
                  Smoothstep(kOffsetNoneZ, kOffsetFullZ, v.z()) * offset;
    if (weight > 0.9f && m == Material::kSkin) {
      const int x = std::clamp(static_cast<int>(uv.x()), 0, image.width - 1);
      const int y = std::clamp(static_cast<int>(uv.y()), 0, image.height - 1);
      const Rgb s = image.at(x, y);
      skin_sum += Eigen::Vector3d(SrgbToLinear(s.r), SrgbToLinear(s.g), SrgbToLinear(s.b));
      skin_weight += 1;
    }
  }
  if (skin_weight > 0) {
    const Eigen::Vector3d mean = skin_sum / skin_weight;
    t.skin = {LinearToSrgb(static_cast<float>(mean.x())),
              LinearToSrgb(static_cast<float>(mean.y())),
              LinearToSrgb(static_cast<float>(mean.z()))};
  }
  t.image = std::move(image);
  return t;
}

}  // namespace mimic
