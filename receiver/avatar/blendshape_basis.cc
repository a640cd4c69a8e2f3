#include "receiver/avatar/blendshape_basis.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>

#include "common/base/status.h"

namespace mimic {
namespace {

using Eigen::Vector3f;

constexpr std::array<std::string_view, kNumArkitShapes> kArkit = {
    "eyeBlinkLeft",     "eyeLookDownLeft",  "eyeLookInLeft",       "eyeLookOutLeft",
    "eyeLookUpLeft",    "eyeSquintLeft",    "eyeWideLeft",         "eyeBlinkRight",
    "eyeLookDownRight", "eyeLookInRight",   "eyeLookOutRight",     "eyeLookUpRight",
    "eyeSquintRight",   "eyeWideRight",     "jawForward",          "jawLeft",
    "jawRight",         "jawOpen",          "mouthClose",          "mouthFunnel",
    "mouthPucker",      "mouthLeft",        "mouthRight",          "mouthSmileLeft",
    "mouthSmileRight",  "mouthFrownLeft",   "mouthFrownRight",     "mouthDimpleLeft",
    "mouthDimpleRight", "mouthStretchLeft", "mouthStretchRight",   "mouthRollLower",
    "mouthRollUpper",   "mouthShrugLower",  "mouthShrugUpper",     "mouthPressLeft",
    "mouthPressRight",  "mouthLowerDownLeft", "mouthLowerDownRight", "mouthUpperUpLeft",
    "mouthUpperUpRight", "browDownLeft",    "browDownRight",       "browInnerUp",
    "browOuterUpLeft",  "browOuterUpRight", "cheekPuff",           "cheekSquintLeft",
    "cheekSquintRight", "noseSneerLeft",    "noseSneerRight",      "tongueOut"};

constexpr std::array<std::string_view, kNumVrmPresets> kVrm = {
    "A", "I", "U", "E", "O", "Blink_L", "Blink_R", "Joy", "Angry", "Sorrow", "Fun"};

int Arkit(std::string_view name) {
  for (int k = 0; k < kNumArkitShapes; ++k) {
    if (kArkit[k] == name) return k;
  }
  MIMIC_CHECK(false);
  return -1;
}

uint32_t AreaBit(FaceArea a) { return 1u << static_cast<int>(a); }
uint32_t Areas(std::initializer_list<FaceArea> areas) {
  uint32_t m = 0;
  for (FaceArea a : areas) m |= AreaBit(a);
  return m;
}

// A Gaussian pull: vertices in `areas` near `centre` move by `move`.
struct Pull {
  Vector3f centre;
  float radius;
  Vector3f move;
  uint32_t areas;
  // Along the skin: the move projected on each vertex's tangent plane
  // (kept at its length), as brows slide over the curved forehead.
  bool tangential = false;
};

// (R_x(angle) - I) rel.
Vector3f RotX(const Vector3f& rel, float angle) {
  const float c = std::cos(angle), s = std::sin(angle);
  return Vector3f(0.f, c * rel.y() - s * rel.z() - rel.y(), s * rel.y() + c * rel.z() - rel.z());
}
// (R_y(angle) - I) rel; +angle turns +z toward +x.
Vector3f RotY(const Vector3f& rel, float angle) {
  const float c = std::cos(angle), s = std::sin(angle);
  return Vector3f(c * rel.x() + s * rel.z() - rel.x(), 0.f, -s * rel.x() + c * rel.z() - rel.z());
}

class Builder {
 public:
  explicit Builder(const FaceGeometry& g) : g_(g), n_(g.mesh.positions.size()) {
    const auto& p = g.mesh.positions;
    corner_ = p[g.mouth_corner[0]];
    mouth_y_ = g.landmarks.mouth_y;
    const float eye_x = g.landmarks.eyeball[0].centre.x();
    brow_inner_ = Mean(FaceArea::kBrow, [&](const Vector3f& q) { return q.x() < eye_x - 8.f; });
    brow_outer_ = Mean(FaceArea::kBrow, [&](const Vector3f& q) { return q.x() > eye_x + 8.f; });
    cheek_ = Mean(FaceArea::kCheek, [](const Vector3f& q) { return q.y() > -25.f && q.z() > 0.f; });
    ala_ = Mean(FaceArea::kNose, [](const Vector3f& q) { return q.y() < -12.f && q.x() > 6.f; });
  }

  DisplacementField Zero() const { return DisplacementField(n_, Vector3f::Zero()); }

  DisplacementField Pulls(std::initializer_list<Pull> pulls) const {
    DisplacementField d = Zero();
    for (size_t v = 0; v < n_; ++v) {
      const uint32_t bit = AreaBit(g_.labels[v].area);
      for (const Pull& h : pulls) {
        if (!(h.areas & bit)) continue;
        const float r2 = (g_.mesh.positions[v] - h.centre).squaredNorm() / (h.radius * h.radius);
        if (r2 >= 9.f) continue;
        Vector3f m = h.move;
        if (h.tangential) {
          const Vector3f& n = g_.mesh.normals[v];
          m -= n * n.dot(m);
          if (m.norm() > 0.f) m *= h.move.norm() / m.norm();
        }
        d[v] += std::exp(-r2) * m;
      }
    }
    return d;
  }

  // Lids of eye e rotated toward closure by the given fractions of their
  // full-closure angle (negative opens).
  DisplacementField Lids(int e, float upper, float lower) const {
    DisplacementField d = Zero();
    for (size_t v = 0; v < n_; ++v) {
      if (g_.eye_of[v] != e) continue;
      const Attachment a = g_.attachment[v];
      const float f = a == Attachment::kUpperLid ? upper : a == Attachment::kLowerLid ? lower : 0.f;
      if (f == 0.f) continue;
      d[v] = RotX(g_.mesh.positions[v] - g_.landmarks.lid_shell[e].centre, f * g_.lid_angle[v]);
    }
    // The upper orbit's sulcus fills as the upper lid comes down, as the
    // model's does (FaceGeometry::sulcus_fill: all of it at blink 1, where
    // the upper lid has turned through 0.88 of its angle).
    if (upper > 0.f && g_.sulcus_fill.size() == n_) {
      const float share = std::min(1.f, upper / 0.88f);
      for (size_t v = 0; v < n_; ++v) {
        if (g_.sulcus_fill[v] > 0.f && (g_.mesh.positions[v].x() > 0.f) == (e == 0)) {
          d[v].z() += share * g_.sulcus_fill[v];
        }
      }
    }
    return d;
  }

  // Eyeball e rotated about its centre: pitch > 0 looks down, yaw > 0
  // looks toward +x (the subject's left).
  DisplacementField Gaze(int e, float pitch, float yaw) const {
    DisplacementField d = Zero();
    const Vector3f& c = g_.landmarks.eyeball[e].centre;
    for (size_t v = 0; v < n_; ++v) {
      if (g_.labels[v].area != FaceArea::kEyeball) continue;
      if ((g_.mesh.positions[v] - c).norm() > 16.f) continue;  // this eye's ball only
      const Vector3f rel = g_.mesh.positions[v] - c;
      d[v] = yaw != 0.f ? RotY(rel, yaw) : RotX(rel, pitch);
    }
    return d;
  }

  float JawWeight(size_t v) const {
    return g_.attachment[v] == Attachment::kJaw ? 1.f : g_.jaw_weight[v];
  }
  // The mandible opened to the face's full opening (face_model.cc's jaw).
  DisplacementField JawOpen() const {
    DisplacementField d = Zero();
    for (size_t v = 0; v < n_; ++v) {
      const float w = JawWeight(v);
      if (w == 0.f) continue;
      d[v] = RotX(g_.mesh.positions[v] - g_.landmarks.jaw_pivot, w * g_.landmarks.jaw_max_angle) +
             w * g_.landmarks.jaw_glide;
    }
    return d;
  }
  DisplacementField JawShift(const Vector3f& move) const {
    DisplacementField d = Zero();
    for (size_t v = 0; v < n_; ++v) d[v] = JawWeight(v) * move;
    return d;
  }

  // The field mirrored x -> -x: what `left` does on the other side.
  DisplacementField Mirror(const DisplacementField& left) const {
    DisplacementField d = Zero();
    for (size_t v = 0; v < n_; ++v) {
      const Vector3f& m = left[g_.mirror[v]];
      d[v] = Vector3f(-m.x(), m.y(), m.z());
    }
    return d;
  }

  const Vector3f& corner() const { return corner_; }
  float mouth_y() const { return mouth_y_; }
  const Vector3f& brow_inner() const { return brow_inner_; }
  const Vector3f& brow_outer() const { return brow_outer_; }
  const Vector3f& cheek() const { return cheek_; }
  const Vector3f& ala() const { return ala_; }

 private:
  template <typename Pred>
  Vector3f Mean(FaceArea area, Pred keep) const {
    Vector3f sum = Vector3f::Zero();
    int n = 0;
    for (size_t v = 0; v < n_; ++v) {
      const Vector3f& q = g_.mesh.positions[v];
      if (g_.labels[v].area != area || q.x() <= 0.f || !keep(q)) continue;
      sum += q;
      ++n;
    }
    MIMIC_CHECK(n > 0);
    return sum / static_cast<float>(n);
  }

  const FaceGeometry& g_;
  size_t n_;
  Vector3f corner_, brow_inner_, brow_outer_, cheek_, ala_;
  float mouth_y_;
};

DisplacementField Sum(std::initializer_list<std::pair<float, const DisplacementField*>> terms) {
  DisplacementField d(terms.begin()->second->size(), Vector3f::Zero());
  for (const auto& [w, f] : terms) {
    for (size_t v = 0; v < d.size(); ++v) d[v] += w * (*f)[v];
  }
  return d;
}

}  // namespace

const std::array<std::string_view, kNumArkitShapes>& ArkitShapeNames() { return kArkit; }
const std::array<std::string_view, kNumVrmPresets>& VrmPresetNames() { return kVrm; }

std::vector<DisplacementField> BuildArkitBasis(const FaceGeometry& g) {
  const Builder b(g);
  std::vector<DisplacementField> s(kNumArkitShapes);
  using A = FaceArea;
  const uint32_t lips = Areas({A::kUpperLip, A::kLowerLip});
  const uint32_t upper = Areas({A::kUpperLip});
  const uint32_t lower = Areas({A::kLowerLip, A::kChin});
  const uint32_t mouth = Areas({A::kUpperLip, A::kLowerLip, A::kCheek, A::kChin});
  const uint32_t brow = Areas({A::kBrow, A::kForehead, A::kEyeSocket});
  const uint32_t cheek = Areas({A::kCheek, A::kEyeSocket});
  const Vector3f c = b.corner();
  const float my = b.mouth_y();
  const Vector3f lip_mid(0.f, my, c.z() + 4.f);
  const Vector3f up(0.f, 1.f, 0.f);
  const Vector3f half(0.5f * c.x(), my, c.z() + 3.f);  // halfway to the corner
  // A left shape and its mirror image on the right.
  auto pair = [&](std::string_view left, std::string_view right, DisplacementField f) {
    s[Arkit(right)] = b.Mirror(f);
    s[Arkit(left)] = std::move(f);
  };
  // A midline shape: `sided` pulls on the left and their mirror images,
  // `mid` pulls once.
  auto both = [&](std::string_view name, std::initializer_list<Pull> sided,
                  std::initializer_list<Pull> mid) {
    const DisplacementField l = b.Pulls(sided);
    const DisplacementField r = b.Mirror(l);
    DisplacementField m = b.Pulls(mid);
    for (size_t v = 0; v < m.size(); ++v) m[v] += l[v] + r[v];
    s[Arkit(name)] = std::move(m);
  };

  // Eyes (eye 0 is the subject's left). The model's blink also lifts the
  // lower lid by 12 % of its closure, as a real blink does.
  pair("eyeBlinkLeft", "eyeBlinkRight", b.Lids(0, 1.f, 0.12f));
  pair("eyeWideLeft", "eyeWideRight", b.Lids(0, -0.3f, 0.f));
  {
    DisplacementField f = b.Lids(0, 0.15f, 0.35f);
    const DisplacementField around = b.Pulls({{b.cheek(), 14.f, {0, 2, 0.5f}, cheek}});
    for (size_t v = 0; v < f.size(); ++v) f[v] += around[v];
    pair("eyeSquintLeft", "eyeSquintRight", std::move(f));
  }
  pair("eyeLookDownLeft", "eyeLookDownRight", b.Gaze(0, 0.4f, 0.f));
  pair("eyeLookUpLeft", "eyeLookUpRight", b.Gaze(0, -0.4f, 0.f));
  pair("eyeLookOutLeft", "eyeLookOutRight", b.Gaze(0, 0.f, 0.5f));
  pair("eyeLookInLeft", "eyeLookInRight", b.Gaze(0, 0.f, -0.5f));

  // Jaw.
  s[Arkit("jawOpen")] = b.JawOpen();
  s[Arkit("jawForward")] = b.JawShift(Vector3f(0.f, 0.f, 6.f));
  pair("jawLeft", "jawRight", b.JawShift(Vector3f(6.f, 0.f, 0.f)));

  // Mouth: corners.
  pair("mouthSmileLeft", "mouthSmileRight", b.Pulls({{c, 14.f, {4, 7, -3}, mouth}}));
  pair("mouthFrownLeft", "mouthFrownRight", b.Pulls({{c, 12.f, {0.5f, -6, 0}, mouth}}));
  pair("mouthDimpleLeft", "mouthDimpleRight", b.Pulls({{c, 12.f, {3, 0, -5}, mouth}}));
  pair("mouthStretchLeft", "mouthStretchRight", b.Pulls({{c, 14.f, {7, -2, -2}, mouth}}));
  // Lips, one side.
  pair("mouthPressLeft", "mouthPressRight",
       b.Pulls({{half + 6.f * up, 8.f, {0, -2, -1}, upper}, {half - 6.f * up, 8.f, {0, 2, -1}, lower}}));
  pair("mouthUpperUpLeft", "mouthUpperUpRight", b.Pulls({{half + 4.f * up, 10.f, {0, 5, 0}, upper}}));
  pair("mouthLowerDownLeft", "mouthLowerDownRight",
       b.Pulls({{half - 4.f * up, 10.f, {0, -5, 0}, lower}}));
  pair("mouthLeft", "mouthRight",
       b.Pulls({{lip_mid, 22.f, {6, 0, 0}, lips}}));
  // Lips, both sides.
  both("mouthClose", {}, {{lip_mid + 4.f * up, 16.f, {0, -3, 0}, upper},
                          {lip_mid - 4.f * up, 16.f, {0, 3, 0}, lower}});
  both("mouthFunnel", {{c, 10.f, {-4, 0, 3}, lips}},
       {{lip_mid + 3.f * up, 12.f, {0, 3, 5}, upper}, {lip_mid - 3.f * up, 12.f, {0, -4, 5}, lower}});
  both("mouthPucker", {{c, 12.f, {-8, 0, 4}, lips}}, {{lip_mid, 14.f, {0, 0, 6}, lips}});
  both("mouthRollLower", {}, {{lip_mid - 5.f * up, 14.f, {0, 2, -3}, lower}});
  both("mouthRollUpper", {}, {{lip_mid + 5.f * up, 14.f, {0, -2, -3}, upper}});
  both("mouthShrugLower", {}, {{lip_mid - 10.f * up, 16.f, {0, 4, 2}, lower}});
  both("mouthShrugUpper", {}, {{lip_mid + 5.f * up, 14.f, {0, 3, 1}, upper}});

  // Brows.
  pair("browDownLeft", "browDownRight",
       b.Pulls({{b.brow_inner(), 12.f, {-2, -5, 1}, brow, true},
                {b.brow_outer(), 14.f, {0, -4, 0}, brow, true}}));
  pair("browOuterUpLeft", "browOuterUpRight",
       b.Pulls({{b.brow_outer(), 18.f, {0, 10, 0}, brow, true}}));
  both("browInnerUp", {{b.brow_inner(), 18.f, {0, 10, 0}, brow, true}}, {});

  // Cheeks and nose.
  both("cheekPuff",
       {{Vector3f(c.x() + 12.f, my + 14.f, c.z() - 2.f), 20.f, {4, 0, 5},
         Areas({A::kCheek, A::kUpperLip, A::kLowerLip, A::kChin, A::kJaw})}},
       {});
  pair("cheekSquintLeft", "cheekSquintRight", b.Pulls({{b.cheek(), 14.f, {0, 4, 1}, cheek}}));
  pair("noseSneerLeft", "noseSneerRight",
       b.Pulls({{b.ala(), 8.f, {0, 3, 1}, Areas({A::kNose, A::kCheek, A::kUpperLip})}}));

  s[Arkit("tongueOut")] = b.Zero();  // no tongue in the mesh
  for (const auto& f : s) MIMIC_CHECK(f.size() == g.mesh.positions.size());
  return s;
}

std::vector<DisplacementField> BuildVrmBasis(const std::vector<DisplacementField>& a) {
  MIMIC_CHECK(a.size() == kNumArkitShapes);
  auto f = [&](std::string_view name) { return &a[Arkit(name)]; };
  // The VRM 0.x presets as ARKit combinations: the vowels as mouth
  // openings and lip shapes, the emotions as their FACS prototypes
  // (Joy AU6+12, Angry AU4+23, Sorrow AU1+15, Fun AU12+25).
  std::vector<DisplacementField> v;
  v.push_back(Sum({{0.8f, f("jawOpen")}}));                                        // A
  v.push_back(Sum({{0.2f, f("jawOpen")}, {0.6f, f("mouthStretchLeft")},
                   {0.6f, f("mouthStretchRight")}}));                              // I
  v.push_back(Sum({{0.1f, f("jawOpen")}, {0.9f, f("mouthPucker")}}));              // U
  v.push_back(Sum({{0.4f, f("jawOpen")}, {0.4f, f("mouthStretchLeft")},
                   {0.4f, f("mouthStretchRight")}}));                              // E
  v.push_back(Sum({{0.5f, f("jawOpen")}, {0.8f, f("mouthFunnel")}}));              // O
  v.push_back(Sum({{1.f, f("eyeBlinkLeft")}}));                                    // Blink_L
  v.push_back(Sum({{1.f, f("eyeBlinkRight")}}));                                   // Blink_R
  v.push_back(Sum({{0.8f, f("mouthSmileLeft")}, {0.8f, f("mouthSmileRight")},
                   {0.6f, f("cheekSquintLeft")}, {0.6f, f("cheekSquintRight")}}));  // Joy
  v.push_back(Sum({{0.8f, f("browDownLeft")}, {0.8f, f("browDownRight")},
                   {0.5f, f("mouthPressLeft")}, {0.5f, f("mouthPressRight")}}));    // Angry
  v.push_back(Sum({{0.8f, f("browInnerUp")}, {0.6f, f("mouthFrownLeft")},
                   {0.6f, f("mouthFrownRight")}}));                                // Sorrow
  v.push_back(Sum({{0.6f, f("mouthSmileLeft")}, {0.6f, f("mouthSmileRight")},
                   {0.3f, f("jawOpen")}}));                                        // Fun
  MIMIC_CHECK(v.size() == kNumVrmPresets);
  return v;
}

}  // namespace mimic
