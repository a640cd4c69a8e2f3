#include "common/face/muscles.h"

#include <algorithm>
#include <cmath>

namespace mimic {
namespace {

constexpr float kHalfPi = 1.57079632679f;
// Cheek pad of zygomatic major at full activation (mm).
constexpr float kCheekOutward = 6.f;
constexpr float kCheekLift = 3.f;

Eigen::Vector3f V(float x, float y, float z) { return Eigen::Vector3f(x, y, z); }

}  // namespace

Eigen::Vector3f LinearDisplacement(const LinearMuscle& m, const Eigen::Vector3f& p) {
  const Eigen::Vector3f axis = m.insertion - m.origin;
  const Eigen::Vector3f rel = p - m.origin;
  const float d = rel.norm();
  const float rs = axis.norm();
  const float rf = rs + m.finish_extra;
  if (d < 1e-4f || d > rf || rs < 1e-4f) return Eigen::Vector3f::Zero();
  const float cos_mu = std::clamp(rel.dot(axis) / (d * rs), -1.f, 1.f);
  const float mu = std::acos(cos_mu);
  if (mu >= m.zone) return Eigen::Vector3f::Zero();
  const float a = std::cos(mu / m.zone * kHalfPi);
  const float r =
      d <= rs ? std::cos((1.f - d / rs) * kHalfPi) : std::cos((d - rs) / (rf - rs) * kHalfPi);
  return m.gain * a * r * (-rel / d);
}

namespace {

// f = cos(rho * pi/2) inside the ellipse (and in front of min_z), else 0.
float SphincterFalloff(const SphincterMuscle& m, const Eigen::Vector3f& p, float* u, float* v) {
  *u = (p.x() - m.centre.x()) / m.semi_x;
  *v = (p.y() - m.centre.y()) / m.semi_y;
  if (p.z() < m.min_z) return 0.f;
  const float rho = std::sqrt(*u * *u + *v * *v);
  return rho >= 1.f ? 0.f : std::cos(rho * kHalfPi);
}

}  // namespace

Eigen::Vector3f SphincterDisplacement(const SphincterMuscle& m, const Eigen::Vector3f& p) {
  float u, v;
  const float f = SphincterFalloff(m, p, &u, &v);
  return f * Eigen::Vector3f(-m.gain_x * u, -m.gain_y * v, 0.f);
}

Eigen::Vector3f SphincterProtrusion(const SphincterMuscle& m, const Eigen::Vector3f& p) {
  float u, v;
  const float f = SphincterFalloff(m, p, &u, &v);
  return Eigen::Vector3f(0.f, 0.f, m.gain_forward * f * f);
}

Eigen::Vector3f MuscleSetDisplacement(const MuscleSet& set, const Eigen::Vector3f& p) {
  Eigen::Vector3f d = Eigen::Vector3f::Zero();
  for (const auto& m : set.linear) d += LinearDisplacement(m, p);
  for (const auto& m : set.sphincter) d += SphincterDisplacement(m, p);
  return d;
}

Eigen::Vector3f ProtrusionDisplacement(const MuscleSet& set, const Eigen::Vector3f& p) {
  Eigen::Vector3f d = Eigen::Vector3f::Zero();
  for (const auto& m : set.sphincter) d += SphincterProtrusion(m, p);
  return d;
}

Eigen::Vector3f BulgeDisplacement(const MuscleSet& set, const Eigen::Vector3f& p,
                                  const Eigen::Vector3f& n) {
  Eigen::Vector3f d = Eigen::Vector3f::Zero();
  for (const BulgePad& b : set.bulge) {
    const float u = (p.x() - b.centre.x()) / b.semi_x, v = (p.y() - b.centre.y()) / b.semi_y;
    const float rho = std::sqrt(u * u + v * v);
    if (rho >= 1.f || p.z() < b.centre.z()) continue;
    const float c = std::cos(rho * kHalfPi);
    d += c * c * (b.outward * n + Eigen::Vector3f(0.f, b.lift, 0.f));
  }
  return d;
}

void AttachMusclesToSurface(const FaceGeometry& g, std::array<MuscleSet, kNumMuscles>* sets) {
  // Front-facing skin only: the face surface the muscles lie under.
  std::vector<Eigen::Vector3f> front;
  for (size_t v = 0; v < g.mesh.vertex_count(); ++v) {
    if (g.attachment[v] == Attachment::kSkin && g.mesh.normals[v].z() > 0.3f)
      front.push_back(g.mesh.positions[v]);
  }
  auto nearest = [&](const Eigen::Vector3f& p, float* dist) {
    float best = 1e9f;
    float z = p.z();
    for (const auto& q : front) {
      const float d = (q.head<2>() - p.head<2>()).squaredNorm();
      if (d < best) {
        best = d;
        z = q.z();
      }
    }
    *dist = std::sqrt(best);
    return z;
  };
  for (auto& set : *sets) {
    for (auto& m : set.linear) {
      float d;
      const float zi = nearest(m.insertion, &d);
      if (d < 4.f) m.insertion.z() = zi - 1.f;
      const float zo = nearest(m.origin, &d);
      if (d < 3.f) m.origin.z() = zo - 5.f;
    }
  }
}

std::array<MuscleSet, kNumMuscles> BuildMuscles(const FaceLandmarks& L) {
  std::array<MuscleSet, kNumMuscles> s;
  const float ex = L.eye_x, ym = L.mouth_y, mw = L.mouth_half_width;
  const float fw = L.face_width, js = L.jaw_size;
  const float cz = L.mouth_corner_z;
  // The brows' insertions rise with the brows; the lip elevators' and
  // depressors' insertions stay on the vermilion's edge.
  const float by = L.brow_dy, lt = L.lip_thickness, es = L.eye_size;
  // Each paired muscle is written for the left side (+x); sx mirrors it.
  for (int side = 0; side < 2; ++side) {
    const float sx = side == 0 ? 1.f : -1.f;
    auto pick = [&](int left, int right) { return side == 0 ? left : right; };
    auto lin = [&](float ox, float oy, float oz, float ix, float iy, float iz, float zone,
                   float extra, float gain) {
      return LinearMuscle{V(sx * ox, oy, oz), V(sx * ix, iy, iz), zone, extra, gain};
    };
    // Brows.
    s[pick(kFrontalisInnerL, kFrontalisInnerR)].linear.push_back(
        lin(ex - 13.f, 70.f, 10.f, ex - 12.f, 21.f + by, 19.f, 0.30f, 4.f, 31.f));
    s[pick(kFrontalisOuterL, kFrontalisOuterR)].linear.push_back(
        lin(ex + 7.f, 68.f, 4.f, ex + 11.f, 21.f + by, 11.f, 0.30f, 4.f, 30.f));
    s[pick(kCorrugatorL, kCorrugatorR)].linear.push_back(
        lin(6.f, 12.f, 20.f, ex - 4.f, 24.f + by, 18.f, 0.5f, 5.f, 24.f));
    // Mouth.
    const float corner_x = mw + 0.5f;
    s[pick(kZygomaticMajorL, kZygomaticMajorR)].linear.push_back(
        lin(52.f * fw, L.MidFaceY(-16.f), -6.f, corner_x, ym, cz, 0.32f, 12.f, 19.f));
    // The cheek pad heaped up over the zygoma, below the eye and lateral to
    // the nose (acts on front skin only: z above the pad's centre).
    s[pick(kZygomaticMajorL, kZygomaticMajorR)].bulge.push_back(BulgePad{
        V(sx * (ex + 4.f), L.MidFaceY(-36.f), -10.f), 17.f * fw, 12.f, kCheekOutward, kCheekLift});
    s[pick(kRisoriusL, kRisoriusR)].linear.push_back(
        lin(66.f * fw, ym - 3.f, -26.f, corner_x, ym, cz, 0.28f, 10.f, 22.f));
    s[pick(kDepressorAnguliOrisL, kDepressorAnguliOrisR)].linear.push_back(
        lin(mw + 12.f, ym - 36.f * js, 2.f, corner_x, ym, cz, 0.34f, 10.f, 11.f));
    s[pick(kLevatorLabiiSuperiorisL, kLevatorLabiiSuperiorisR)].linear.push_back(
        lin(ex - 7.f, L.MidFaceY(-20.f), 8.f, 11.f, ym + 5.f * lt, 22.f, 0.30f, 8.f, 18.f));
    s[pick(kLevatorLabiiAlaequeNasiL, kLevatorLabiiAlaequeNasiR)].linear.push_back(
        lin(12.f, L.nose_tip_y + 20.f, 18.f, 16.f, ym + 7.f * lt, 22.f, 0.2f, 7.f, 15.f));
    // Depressor labii inferioris: one control, both sides.
    s[kDepressorLabiiInferioris].linear.push_back(
        lin(17.f, L.chin_y + 4.f, 6.f, 9.f, ym - 5.f * lt, 20.f, 0.42f, 8.f, 11.f));
    // Orbicularis oculi: sphincter around each eye (the lids are kinematic).
    SphincterMuscle oo;
    oo.centre = V(sx * ex, -2.f, 0.f);
    oo.semi_x = 23.f * es;
    oo.semi_y = 15.f * es;
    oo.gain_x = 5.f;
    oo.gain_y = 8.f;
    oo.min_z = -20.f;
    s[pick(kOrbicularisOculiL, kOrbicularisOculiR)].sphincter.push_back(oo);
  }
  for (int c : {kLevatorLabiiSuperiorisL, kLevatorLabiiSuperiorisR, kLevatorLabiiAlaequeNasiL,
                kLevatorLabiiAlaequeNasiR}) {
    s[c].lip = MuscleSet::Lip::kUpper;
  }
  s[kDepressorLabiiInferioris].lip = MuscleSet::Lip::kLower;
  s[kMentalis].lip = MuscleSet::Lip::kLower;
  // Mentalis: draws the chin pad up and pushes it forward.
  s[kMentalis].linear.push_back(
      LinearMuscle{V(0, ym + 16.f, 6.f), V(0, L.chin_y - 4.f, 12.f), 0.32f, 8.f, 10.f});
  const SphincterMuscle chin{.centre = V(0, L.chin_y + 8.f, 10.f),
                             .semi_x = 20.f,
                             .semi_y = 18.f,
                             .gain_x = 0.f,
                             .gain_y = 0.f,
                             .gain_forward = 3.f,
                             .min_z = -10.f};
  s[kMentalis].sphincter.push_back(chin);
  // Orbicularis oris: purses the lips toward the midline and forward.
  const SphincterMuscle oris{.centre = V(0, ym, 0),
                             .semi_x = mw * 1.5f,
                             .semi_y = 24.f,
                             .gain_x = 19.f,
                             .gain_y = 6.f,
                             .gain_forward = 8.f,
                             .min_z = -15.f};
  s[kOrbicularisOris].sphincter.push_back(oris);
  return s;
}

}  // namespace mimic
