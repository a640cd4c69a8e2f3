// FaceModel implementation: geometry (face_geometry.h), Waters muscles
// (muscles.h), linear layered tissue (skin_dynamics.h), and the kinematic
// parts:
//
// Jaw (Parke & Waters 1996, ch. 7: the mandible rotates about the condyle
// axis): a rotation R_x(theta) about the x axis through the condyles P with
// theta = jaw_open * theta_max, plus the forward glide g of the condyles
// onto the articular eminence. A rigid vertex with jaw weight w moves by
//     d = (R_x(w theta) - I)(p - P) + w jaw_open g
// (teeth and mouth floor: w = 1); under a skin node the same expression
// gives the bone anchor its fascia spring pulls toward.
//
// Eyelids: each lid vertex lies on (or outside) the lid shell, an
// ellipsoid about the eye centre c whose y-z sections are circles. Closing
// is a rotation about the x axis through c,
//     d = (R_x(f * phi_v) - I)(p - c),
// phi_v = the vertex's full-closure angle (the angle between the upper and
// lower margin in its column, times a falloff away from the margin). Such
// a rotation keeps (dx/rx)^2 + (dy^2 + dz^2)/r^2 constant, so a lid never
// enters the eyeball. The closure fractions are
//     f_lower = 0.12 b + 0.30 s,  f_upper = min(1 - f_lower, 0.25 s + b (1 - f_lower))
// for blink b (upper_eyelid) and squint s (orbicularis_oculi), so the
// margins meet exactly at b = 1 and never cross.
//
// Sulcus fill: the open eye's upper lid folds back under the brow into a
// deep sulcus; as the lid comes down the fold smooths out and the skin
// from the lash line to the brow is drawn over the eye (the orbital fat
// behind it moves forward too). Turned alone, the shut lid left the sulcus
// as a dark, downward-facing wall between a pale lid and the brow, and a
// landmark detector read the wall and the lash line as the two edges of an
// open eye. So each head-grid column over the upper socket
// (FaceGeometry::upper_orbit_columns) is measured once on the settled face
// with both lids shut, and every vertex between the margin and the brow's
// most forward point comes forward (+z) by its depth d under the upper
// hull of the column's profile (y, z), the skin drawn taut, times the
// column's share w (1 over the middle of the socket, 0 at its ends):
//     dz = w d * f_upper / f_upper(b = 1),
// added over the tissue's displacement, which does not carry it.
//
// Wrinkles (FaceMesh::wrinkle): skin that a muscle compresses across its
// pull folds; the renderer shades the folds (activation-weighted wrinkle
// shading, as in Bando et al., "A simple method for modeling wrinkles on
// human skin", Pacific Graphics 2002, and most game face rigs). Per vertex
// the model keeps a static mask m and line coordinate on the rest shape,
// and the depth is the mask times the activation of the muscles that make
// the fold:
//   forehead (frontalis, horizontal lines):  m_f * (0.55 inner + 0.45 outer)
//     of the vertex's side (blended across the midline), phase = y - 0.004 x^2
//     so the lines arch like a real forehead's;
//   crow's feet (orbicularis oculi, radial lines at the eye's outer
//     corner):  m_c * squint, phase = 30 mm times the angle about the corner;
//   nasolabial fold (zygomatic major heaps the cheek against the lip; the
//     upper-lip elevators deepen it):  m_n * min(1, zyg + 0.6 lls + 0.3 llan),
//     distance to a curve from the nose wing to beside the mouth corner,
//     the mask 0.55 toward the nose rising to 1 beside the corner;
//   infraorbital furrow (under the lower lid, where the squint and the
//     raised cheek meet):  m_i * min(1, 0.6 squint + 0.5 zyg), distance to
//     an ellipse under the eye.
// Lines and crow's feet share a channel, as do the fold and the furrow;
// the sign of the depth tells the renderer the kind (FaceMesh::wrinkle).
// The depth follows the activations, not the tissue's lag.
//
// Commissures: as the mandible drops, the lips stretch over the opening
// and their corners are drawn toward the midline (the mouth of a person
// saying "ah" is no wider than at rest, and a yawn is narrower). Under the
// perioral skin the anchors move by
//     dx = -kCommissureDraw * jaw_open * x * w(p),
// w = 1 inside the lip ring, falling off within 12 mm beyond the corners
// and 10-22 mm above and below the stomion, front of the face only.
//
// Jaw and lid inputs pass through critically damped second-order actuators
// (omega_jaw, omega_lid), which stand in for the mass of the mandible and
// the lids; muscle forces act directly on the tissue, whose own dynamics
// give the lag.
#include "common/face/face_model.h"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>
#include <vector>

#include "common/base/status.h"
#include "common/face/face_geometry.h"
#include "common/face/muscles.h"
#include "common/face/skin_dynamics.h"

namespace mimic {
namespace {

using Field = SkinDynamics::Field;

constexpr double kJawOmega = 32.0;       // rad/s
constexpr double kLidOmega = 55.0;       // rad/s
constexpr float kEyeGuardMargin = 0.4f;  // mm between eyeball and any skin
constexpr float kCommissureDraw = 0.4f;  // fraction of |x| the corners move in at full jaw
// Longer calls than this put the face in equilibrium instead of stepping:
// the slowest mode has long settled.
constexpr double kMaxStepSeconds = 5.0;

// Critically damped second-order follower, backward Euler (no overshoot).
struct Actuator {
  double x = 0, v = 0;
  void Step(double target, double omega, double h) {
    v = (v + h * omega * omega * (target - x)) / (1.0 + 2.0 * h * omega + h * h * omega * omega);
    x += h * v;
    if (target == 0.0 && std::abs(x) < 1e-7 && std::abs(v) < 1e-6) x = v = 0;
  }
  void Set(double target) { x = target, v = 0; }
};

struct Kinematics {
  double jaw = 0;  // jaw_open actuator state
  double blink[2] = {0, 0};
  double squint[2] = {0, 0};
};

double LowerClosure(double b, double s) { return 0.12 * b + 0.30 * s; }
double UpperClosure(double b, double s) {
  return std::min(1.0 - LowerClosure(b, s), 0.25 * s + b * (1.0 - LowerClosure(b, s)));
}

Eigen::Vector3f RotateX(const Eigen::Vector3f& rel, double angle) {
  // (R_x(angle) - I) rel, exact zero for angle 0. Jaw and lid angles stay
  // below 0.8 rad, where these Taylor series are exact to < 1e-6 and much
  // cheaper than sincos for the thousands of vertices rotated per step.
  if (angle == 0.0) return Eigen::Vector3f::Zero();
  const double a2 = angle * angle;
  const double s =
      angle * (1.0 - a2 / 6.0 * (1.0 - a2 / 20.0 * (1.0 - a2 / 42.0 * (1.0 - a2 / 72.0))));
  const double c =
      -a2 / 2.0 * (1.0 - a2 / 12.0 * (1.0 - a2 / 30.0 * (1.0 - a2 / 56.0 * (1.0 - a2 / 90.0))));
  return Eigen::Vector3f(0.f, static_cast<float>(c * rel.y() - s * rel.z()),
                         static_cast<float>(s * rel.y() + c * rel.z()));
}

}  // namespace

struct FaceModel::Impl {
  FaceGeometry geo;
  std::array<MuscleSet, kNumMuscles> muscles;
  std::vector<int> free_nodes;       // vertex of each free node
  std::vector<int> boundary_nodes;   // vertex of each boundary slot
  std::vector<int> kinematic_nodes;  // every vertex that is not a free node
  std::vector<int> anchored;         // free nodes whose bone moves with the jaw
  // Anchor motion (x, mm) of the lip ring's free nodes at full jaw.
  std::vector<std::pair<int, float>> commissure;
  // The sulcus fill's vertices: (vertex, eye, FaceGeometry::sulcus_fill).
  std::vector<std::tuple<int, int, float>> sulcus;
  std::vector<Field> fields;   // Waters field per control (free nodes)
  std::vector<int> eye_guard;  // vertices checked against the eyeballs
  std::unique_ptr<SkinDynamics> dyn;
  MotorVector target = MotorVector::Zero();
  Field force;
  Actuator jaw, blink[2], squint[2];
  double carry = 0;
  int64_t steps = 0;
  // The output mesh is rebuilt on demand: callers that step many times per
  // frame only pay for positions and normals once.
  mutable FaceMesh mesh;
  mutable bool mesh_stale = false;

  explicit Impl(const Conformation& conformation);
  Kinematics State() const {
    Kinematics k;
    k.jaw = jaw.x;
    for (int e = 0; e < 2; ++e) {
      k.blink[e] = blink[e].x;
      k.squint[e] = squint[e].x;
    }
    return k;
  }
  static Kinematics SettledState(const MotorVector& y) {
    Kinematics k;
    k.jaw = y[kJawOpen];
    k.blink[0] = y[kUpperEyelidL];
    k.blink[1] = y[kUpperEyelidR];
    k.squint[0] = y[kOrbicularisOculiL];
    k.squint[1] = y[kOrbicularisOculiR];
    return k;
  }
  Eigen::Vector3f Kinematic(int v, const Kinematics& k) const;
  void Drive(const Kinematics& k, Field* g) const;
  Field Force(const MotorVector& y) const;
  void Positions(const Field& u, const Kinematics& k, std::vector<Eigen::Vector3f>* out) const;
  void GuardEyes(std::vector<Eigen::Vector3f>* p) const;
  void UpdateMesh() const;
  // Wrinkle fields (see the header comment): static masks per vertex.
  enum class Line : uint8_t { kNone, kForehead, kCrowsFeet };
  enum class Crease : uint8_t { kNone, kNasolabial, kInfraorbital };
  struct WrinkleSite {
    Line line = Line::kNone;
    Crease crease = Crease::kNone;
    float line_mask = 0.f, phase = 0.f, crease_mask = 0.f, crease_distance = 100.f;
    float left = 0.f;  // 0 = right side, 1 = left side, blended at the midline
  };
  std::vector<WrinkleSite> wrinkle_sites;
  void BuildWrinkleSites();
  void UpdateWrinkles(FaceMesh* out) const;
  void BuildCommissure();
  void BuildSulcusFill();
};

namespace {

float SmoothStep(float a, float b, float x) {
  const float t = std::clamp((x - a) / (b - a), 0.f, 1.f);
  return t * t * (3.f - 2.f * t);
}

}  // namespace

void FaceModel::Impl::BuildWrinkleSites() {
  const FaceLandmarks& L = geo.landmarks;
  const int nv = static_cast<int>(geo.mesh.vertex_count());
  wrinkle_sites.assign(nv, WrinkleSite{});
  // The renderer differentiates the interpolated phase and distance across
  // each triangle, so both must be continuous wherever a triangle has a
  // non-zero depth, and every mask must reach zero smoothly (over a few
  // edges, which are 3-5 mm here) before the skin it may not cover. So:
  // the fields are computed on every vertex, whatever its area; each mask
  // is a smooth function of position times a ramp over the mesh graph
  // away from the vertices no wrinkle may touch (lids, lips, eyeballs, the
  // inside of the mouth, skin facing away); and where two kinds of fold
  // share a channel (forehead lines and crow's feet; the nasolabial fold
  // and the infraorbital furrow) a vertex takes the kind with the larger
  // mask over its one-ring, so a triangle never mixes two phases.
  std::vector<std::vector<int>> ring(nv);
  for (const auto& t : geo.mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      ring[t[k]].push_back(static_cast<int>(t[(k + 1) % 3]));
      ring[t[k]].push_back(static_cast<int>(t[(k + 2) % 3]));
    }
  }
  constexpr int kRampHops = 3;
  std::vector<int> hops(nv, kRampHops);
  std::vector<int> frontier;
  for (int v = 0; v < nv; ++v) {
    const Material m = geo.mesh.materials[v];
    const FaceArea area = geo.labels[v].area;
    const bool eligible =
        geo.attachment[v] == Attachment::kSkin && geo.mesh.normals[v].z() >= 0.1f &&
        (m == Material::kSkin || m == Material::kBrow) && area != FaceArea::kUpperLid &&
        area != FaceArea::kLowerLid && area != FaceArea::kEyeball;
    if (!eligible) {
      hops[v] = 0;
      frontier.push_back(v);
    }
  }
  for (int h = 1; h < kRampHops && !frontier.empty(); ++h) {
    std::vector<int> next;
    for (int v : frontier) {
      for (int u : ring[v]) {
        if (hops[u] > h) {
          hops[u] = h;
          next.push_back(u);
        }
      }
    }
    frontier = std::move(next);
  }
  // The nasolabial fold's line (left side; mirrored by |x|): a quadratic
  // Bezier from above the nose wing, bowing out, to beside and below the
  // mouth corner.
  const Eigen::Vector2f p0(19.f * L.face_width, L.subnasale_y + 9.f);
  const Eigen::Vector2f p1(L.mouth_half_width + 14.f, L.mouth_y + 8.f);
  const Eigen::Vector2f p2(L.mouth_half_width + 9.f, L.mouth_y - 14.f);
  constexpr int kSamples = 48;
  std::array<Eigen::Vector2f, kSamples + 1> curve;
  for (int k = 0; k <= kSamples; ++k) {
    const float t = static_cast<float>(k) / kSamples;
    curve[k] = (1 - t) * (1 - t) * p0 + 2 * t * (1 - t) * p1 + t * t * p2;
  }
  // The lateral canthus (crow's feet radiate from it) and the arc of the
  // infraorbital furrow under the lower lid (semi-axes in mm).
  const float canthus_x = L.fissure_outer_x, canthus_y = 1.f;
  constexpr float kFurrowX = 17.f, kFurrowY = 13.f;
  // Per vertex: masks and fields of the four kinds.
  std::vector<float> forehead_mask(nv), crows_mask(nv), fold_mask(nv), furrow_mask(nv);
  std::vector<float> forehead_phase(nv), crows_phase(nv), fold_distance(nv), furrow_distance(nv);
  for (int v = 0; v < nv; ++v) {
    const Eigen::Vector3f& p = geo.mesh.positions[v];
    wrinkle_sites[v].left = SmoothStep(-8.f, 8.f, p.x());
    const float ramp = SmoothStep(0.f, static_cast<float>(kRampHops), static_cast<float>(hops[v]));
    const float ax = std::abs(p.x());
    // Forehead: from above the brow hair (its painted outline) to the
    // hairline, fading at the temples and toward the orbit below.
    const float above_brow = -geo.mesh.paint[v].x();
    forehead_mask[v] = ramp * SmoothStep(0.5f, 3.f, above_brow) * SmoothStep(14.f, 22.f, p.y()) *
                       (1.f - SmoothStep(52.f, 60.f, p.y())) *
                       (1.f - SmoothStep(40.f, 52.f, ax * (1.f / L.face_width)));
    forehead_phase[v] = p.y() - 0.004f * p.x() * p.x();
    // Crow's feet: short radial lines from 4 to 17 mm out of the canthus,
    // fanning over +-0.6 rad; the phase is the angle about the canthus
    // times 30 mm, so the renderer's line period gives one line per 0.3 rad.
    const float cx = ax - canthus_x, cy = p.y() - canthus_y;
    const float angle = std::atan2(cy, std::max(cx, 1e-3f));
    crows_mask[v] = ramp * SmoothStep(3.f, 8.f, cx) * (1.f - SmoothStep(11.f, 17.f, cx)) *
                    (1.f - SmoothStep(0.3f, 0.65f, std::abs(angle)));
    crows_phase[v] = 30.f * angle;
    // Nasolabial fold: signed distance to the line, > 0 lateral of it (the
    // line runs downward), fading past its ends and 6-11 mm off it.
    {
      const Eigen::Vector2f q(ax, p.y());
      float best = 1e9f;
      int at = 0;
      for (int k = 0; k <= kSamples; ++k) {
        const float d = (curve[k] - q).squaredNorm();
        if (d < best) best = d, at = k;
      }
      const Eigen::Vector2f tangent =
          curve[std::min(at + 1, kSamples)] - curve[std::max(at - 1, 0)];
      const Eigen::Vector2f rel = q - curve[at];
      const float side = tangent.x() * rel.y() - tangent.y() * rel.x() < 0.f ? 1.f : -1.f;
      const float end = std::min(at, kSamples - at) / static_cast<float>(kSamples);
      // Shallower toward the nose than beside the mouth's corners.
      const float along = static_cast<float>(at) / kSamples;
      fold_mask[v] = ramp * SmoothStep(0.f, 0.15f, end) *
                     (1.f - SmoothStep(6.f, 11.f, std::sqrt(best))) *
                     (0.55f + 0.45f * SmoothStep(0.15f, 0.6f, along));
      fold_distance[v] = side * std::sqrt(best);
    }
    // Infraorbital furrow: distance to the furrow's ellipse, approximately
    // (rho - 1) times the vertical semi-axis; > 0 below it, on the heaped
    // cheek.
    {
      const float ex = ax - L.eye_x;
      const float rho = std::hypot(ex / kFurrowX, p.y() / kFurrowY);
      furrow_distance[v] = (rho - 1.f) * kFurrowY;
      furrow_mask[v] = ramp * (1.f - SmoothStep(0.55f, 0.95f, std::abs(ex) / kFurrowX)) *
                       SmoothStep(4.f, 9.f, -p.y()) *
                       (1.f - SmoothStep(4.f, 8.f, std::abs(furrow_distance[v])));
    }
  }
  auto ring_max = [&](const std::vector<float>& mask, int v) {
    float m = mask[v];
    for (int u : ring[v]) m = std::max(m, mask[u]);
    return m;
  };
  for (int v = 0; v < nv; ++v) {
    WrinkleSite& w = wrinkle_sites[v];
    if (ring_max(crows_mask, v) > ring_max(forehead_mask, v)) {
      w.line = Line::kCrowsFeet;
      w.line_mask = crows_mask[v];
      w.phase = crows_phase[v];
    } else {
      w.line = Line::kForehead;
      w.line_mask = forehead_mask[v];
      w.phase = forehead_phase[v];
    }
    if (ring_max(furrow_mask, v) > ring_max(fold_mask, v)) {
      w.crease = Crease::kInfraorbital;
      w.crease_mask = furrow_mask[v];
      w.crease_distance = furrow_distance[v];
    } else {
      w.crease = Crease::kNasolabial;
      w.crease_mask = fold_mask[v];
      w.crease_distance = fold_distance[v];
    }
  }
  geo.mesh.wrinkle.assign(nv, Eigen::Vector4f::Zero());
  for (int v = 0; v < nv; ++v) {
    geo.mesh.wrinkle[v] =
        Eigen::Vector4f(0.f, wrinkle_sites[v].phase, 0.f, wrinkle_sites[v].crease_distance);
  }
}

void FaceModel::Impl::UpdateWrinkles(FaceMesh* out) const {
  const MotorVector& y = target;
  // [0] = right, [1] = left.
  const float brow[2] = {0.55f * y[kFrontalisInnerR] + 0.45f * y[kFrontalisOuterR],
                         0.55f * y[kFrontalisInnerL] + 0.45f * y[kFrontalisOuterL]};
  const float squint[2] = {y[kOrbicularisOculiR], y[kOrbicularisOculiL]};
  auto fold_of = [&](int zyg, int lls, int llan) {
    return std::min(1.f, y[zyg] + 0.6f * y[lls] + 0.3f * y[llan]);
  };
  const float fold[2] = {
      fold_of(kZygomaticMajorR, kLevatorLabiiSuperiorisR, kLevatorLabiiAlaequeNasiR),
      fold_of(kZygomaticMajorL, kLevatorLabiiSuperiorisL, kLevatorLabiiAlaequeNasiL)};
  const float furrow[2] = {std::min(1.f, 0.6f * squint[0] + 0.5f * y[kZygomaticMajorR]),
                           std::min(1.f, 0.6f * squint[1] + 0.5f * y[kZygomaticMajorL])};
  auto blend = [](const float(&both)[2], float left) {
    return both[0] + left * (both[1] - both[0]);
  };
  out->wrinkle.resize(wrinkle_sites.size());
  for (size_t v = 0; v < wrinkle_sites.size(); ++v) {
    const WrinkleSite& w = wrinkle_sites[v];
    float line = 0.f, crease = 0.f;
    // The sign tells the renderer the kind (FaceMesh::wrinkle).
    if (w.line == Line::kForehead) line = w.line_mask * blend(brow, w.left);
    if (w.line == Line::kCrowsFeet) line = -w.line_mask * blend(squint, w.left);
    if (w.crease == Crease::kNasolabial) crease = w.crease_mask * blend(fold, w.left);
    if (w.crease == Crease::kInfraorbital) crease = -w.crease_mask * blend(furrow, w.left);
    out->wrinkle[v] = Eigen::Vector4f(line, w.phase, crease, w.crease_distance);
  }
}

FaceModel::Impl::Impl(const Conformation& conformation) {
  geo = BuildFaceGeometry(conformation);
  muscles = BuildMuscles(geo.landmarks);
  AttachMusclesToSurface(geo, &muscles);
  const int nv = static_cast<int>(geo.mesh.vertex_count());
  std::vector<int> free_of(nv, -1), boundary_of(nv, -1);
  for (int v = 0; v < nv; ++v) {
    if (geo.attachment[v] == Attachment::kSkin) {
      free_of[v] = static_cast<int>(free_nodes.size());
      free_nodes.push_back(v);
    } else {
      kinematic_nodes.push_back(v);
    }
  }
  std::vector<std::array<uint32_t, 2>> edges = geo.skin_edges;
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<std::array<int, 2>> dyn_edges;
  for (const auto& e : edges) {
    int a = static_cast<int>(e[0]), b = static_cast<int>(e[1]);
    if (free_of[a] < 0) std::swap(a, b);
    if (free_of[a] < 0) continue;
    if (free_of[b] >= 0) {
      dyn_edges.push_back({free_of[a], free_of[b]});
    } else {
      if (boundary_of[b] < 0) {
        boundary_of[b] = static_cast<int>(boundary_nodes.size());
        boundary_nodes.push_back(b);
      }
      dyn_edges.push_back({free_of[a], static_cast<int>(free_nodes.size()) + boundary_of[b]});
    }
  }
  dyn = std::make_unique<SkinDynamics>(static_cast<int>(free_nodes.size()),
                                       static_cast<int>(boundary_nodes.size()), dyn_edges,
                                       SkinDynamics::Params{});
  for (int i = 0; i < static_cast<int>(free_nodes.size()); ++i) {
    if (geo.jaw_weight[free_nodes[i]] > 0.f) anchored.push_back(i);
  }
  BuildCommissure();
  // Waters fields at the rest positions: the sliding part tangential, then
  // protrusion and bulges (muscles.h).
  fields.assign(kNumMuscles, Field::Zero(static_cast<int>(free_nodes.size()), 3));
  for (int c = 0; c < kNumMuscles; ++c) {
    if (muscles[c].empty()) continue;
    for (int i = 0; i < static_cast<int>(free_nodes.size()); ++i) {
      const int v = free_nodes[i];
      const bool lower = geo.jaw_weight[v] >= 0.5f;
      if (muscles[c].lip == MuscleSet::Lip::kUpper && lower) continue;
      if (muscles[c].lip == MuscleSet::Lip::kLower && !lower) continue;
      Eigen::Vector3f d = MuscleSetDisplacement(muscles[c], geo.mesh.positions[v]);
      const Eigen::Vector3f& n = geo.mesh.normals[v];
      d -= n * n.dot(d);
      d += ProtrusionDisplacement(muscles[c], geo.mesh.positions[v]);
      d += BulgeDisplacement(muscles[c], geo.mesh.positions[v], n);
      fields[c].row(i) = d.transpose();
    }
  }
  for (int v = 0; v < nv; ++v) {
    if (geo.labels[v].area == FaceArea::kEyeball) continue;
    for (int e = 0; e < 2; ++e) {
      if ((geo.mesh.positions[v] - geo.landmarks.eyeball[e].centre).norm() <
          24.f * geo.landmarks.eye_size) {
        eye_guard.push_back(v);
        break;
      }
    }
  }
  // The rest shape itself must respect the eyeballs.
  GuardEyes(&geo.mesh.positions);
  BuildSulcusFill();
  ComputeNormals(&geo.mesh, geo.normal_twins);
  BuildWrinkleSites();
  force = Field::Zero(static_cast<int>(free_nodes.size()), 3);
  mesh = geo.mesh;
}

Eigen::Vector3f FaceModel::Impl::Kinematic(int v, const Kinematics& k) const {
  const Eigen::Vector3f& p = geo.mesh.positions[v];
  const Attachment a = geo.attachment[v];
  if (a == Attachment::kUpperLid || a == Attachment::kLowerLid) {
    const int e = geo.eye_of[v];
    const double b = std::clamp(k.blink[e], 0.0, 1.0), s = std::clamp(k.squint[e], 0.0, 1.0);
    const double f_lower = LowerClosure(b, s);
    const double f_upper = UpperClosure(b, s);
    const double f = a == Attachment::kUpperLid ? f_upper : f_lower;
    return RotateX(p - geo.landmarks.lid_shell[e].centre, f * geo.lid_angle[v]);
  }
  const float w = geo.jaw_weight[v];
  if (w == 0.f) return Eigen::Vector3f::Zero();
  const double open = std::clamp(k.jaw, 0.0, 1.0);
  return RotateX(p - geo.landmarks.jaw_pivot, w * open * geo.landmarks.jaw_max_angle) +
         static_cast<float>(w * open) * geo.landmarks.jaw_glide;
}

void FaceModel::Impl::Drive(const Kinematics& k, Field* g) const {
  Field boundary(static_cast<int>(boundary_nodes.size()), 3);
  for (size_t j = 0; j < boundary_nodes.size(); ++j) {
    boundary.row(j) = Kinematic(boundary_nodes[j], k).transpose();
  }
  Field anchor = Field::Zero(static_cast<int>(free_nodes.size()), 3);
  for (int i : anchored) anchor.row(i) = Kinematic(free_nodes[i], k).transpose();
  const double open = std::clamp(k.jaw, 0.0, 1.0);
  if (open > 0.0) {
    for (const auto& [i, dx] : commissure) anchor(i, 0) += static_cast<float>(open) * dx;
  }
  *g = dyn->Drive(boundary, anchor);
}

Field FaceModel::Impl::Force(const MotorVector& y) const {
  Field f = Field::Zero(static_cast<int>(free_nodes.size()), 3);
  for (int c = 0; c < kNumMuscles; ++c) {
    if (y[c] != 0.f && !muscles[c].empty()) f += y[c] * fields[c];
  }
  return static_cast<float>(dyn->anchor_stiffness()) * f;
}

void FaceModel::Impl::BuildCommissure() {
  const FaceLandmarks& L = geo.landmarks;
  commissure.clear();
  for (size_t i = 0; i < free_nodes.size(); ++i) {
    const Eigen::Vector3f& p = geo.mesh.positions[free_nodes[i]];
    const float ax = std::abs(p.x()), dy = std::abs(p.y() - L.mouth_y);
    const float w = (1.f - SmoothStep(L.mouth_half_width, L.mouth_half_width + 12.f, ax)) *
                    (1.f - SmoothStep(10.f, 22.f, dy)) *
                    SmoothStep(L.mouth_corner_z - 16.f, L.mouth_corner_z - 6.f, p.z());
    if (w > 0.f) commissure.emplace_back(static_cast<int>(i), -kCommissureDraw * p.x() * w);
  }
}

void FaceModel::Impl::BuildSulcusFill() {
  sulcus.clear();
  geo.sulcus_fill.assign(geo.mesh.vertex_count(), 0.f);
  // The face with both lids shut (blink 1), before any fill.
  const Kinematics k = SettledState([] {
    MotorVector y = MotorVector::Zero();
    y[kUpperEyelidL] = y[kUpperEyelidR] = 1.f;
    return y;
  }());
  Field g;
  Drive(k, &g);
  std::vector<Eigen::Vector3f> shut;
  Positions(dyn->Solve(g), k, &shut);
  for (int e = 0; e < 2; ++e) {
    for (const UpperOrbitColumn& orbit : geo.upper_orbit_columns[e]) {
      const std::vector<uint32_t>& column = orbit.vertices;
      // The column's profile (height, depth), bottom first, up to the
      // brow's most forward point; its upper hull is the skin drawn taut.
      std::vector<Eigen::Vector2f> q;
      for (uint32_t v : column) q.emplace_back(shut[v].y(), shut[v].z());
      size_t brow = 0;
      for (size_t i = 0; i < q.size(); ++i) {
        if (q[i].y() > q[brow].y()) brow = i;
      }
      std::vector<size_t> hull;
      for (size_t i = 0; i <= brow; ++i) {
        while (hull.size() >= 2) {
          const Eigen::Vector2f a = q[hull[hull.size() - 2]], b = q[hull.back()];
          const float turn =
              (b.x() - a.x()) * (q[i].y() - a.y()) - (b.y() - a.y()) * (q[i].x() - a.x());
          if (turn < 0.f) break;
          hull.pop_back();
        }
        hull.push_back(i);
      }
      for (size_t h = 0; h + 1 < hull.size(); ++h) {
        const Eigen::Vector2f a = q[hull[h]], b = q[hull[h + 1]];
        if (b.x() <= a.x()) continue;
        for (size_t i = hull[h] + 1; i < hull[h + 1]; ++i) {
          const float t = (q[i].x() - a.x()) / (b.x() - a.x());
          const float depth = a.y() + t * (b.y() - a.y()) - q[i].y();
          if (depth <= 0.f) continue;
          geo.sulcus_fill[column[i]] = orbit.fill * depth;
          sulcus.emplace_back(static_cast<int>(column[i]), e, orbit.fill * depth);
        }
      }
    }
  }
}

void FaceModel::Impl::GuardEyes(std::vector<Eigen::Vector3f>* p) const {
  for (int v : eye_guard) {
    for (int e = 0; e < 2; ++e) {
      const Ellipsoid& eb = geo.landmarks.eyeball[e];
      Ellipsoid guard = eb;
      guard.radii.array() += kEyeGuardMargin;
      const float level = guard.Level((*p)[v]);
      if (level < 1.f) {
        const Eigen::Vector3f rel = (*p)[v] - eb.centre;
        (*p)[v] = eb.centre + rel / std::sqrt(std::max(level, 1e-6f));
      }
    }
  }
}

void FaceModel::Impl::Positions(const Field& u, const Kinematics& k,
                                std::vector<Eigen::Vector3f>* out) const {
  const auto& rest = geo.mesh.positions;
  out->resize(rest.size());
  // Only the kinematic vertices need Kinematic(); the free ones are set next.
  for (int v : kinematic_nodes) (*out)[v] = rest[v] + Kinematic(v, k);
  for (size_t i = 0; i < free_nodes.size(); ++i) {
    (*out)[free_nodes[i]] = rest[free_nodes[i]] + u.row(i).transpose();
  }
  // The sulcus fill, in proportion to the upper lid's closure (blink 1: all
  // of it), over whatever the tissue did.
  double share[2];
  for (int e = 0; e < 2; ++e) {
    share[e] = UpperClosure(std::clamp(k.blink[e], 0.0, 1.0), std::clamp(k.squint[e], 0.0, 1.0)) /
               UpperClosure(1.0, 0.0);
  }
  for (const auto& [v, e, dz] : sulcus) {
    if (share[e] > 0.0) (*out)[v].z() += static_cast<float>(share[e]) * dz;
  }
  GuardEyes(out);
}

void FaceModel::Impl::UpdateMesh() const {
  Positions(dyn->displacement(), State(), &mesh.positions);
  ComputeNormals(&mesh, geo.normal_twins);
  UpdateWrinkles(&mesh);
  mesh_stale = false;
}

FaceModel::FaceModel(const Conformation& conformation)
    : impl_(std::make_unique<Impl>(conformation)) {}
FaceModel::~FaceModel() = default;
FaceModel::FaceModel(FaceModel&&) noexcept = default;
FaceModel& FaceModel::operator=(FaceModel&&) noexcept = default;

void FaceModel::SetActivations(const MotorVector& y) {
  MotorVector t = ClampToRange(y);
  for (int c = kNumMuscles; c < kNumControls; ++c) t[c] = 0.f;
  if (t == impl_->target) return;
  impl_->target = t;
  impl_->force = impl_->Force(t);
}

void FaceModel::Step(double seconds) {
  Impl& m = *impl_;
  if (!std::isfinite(seconds) || seconds <= 0) return;
  if (seconds > kMaxStepSeconds) {
    Settle(m.target);
    m.steps += static_cast<int64_t>(seconds / m.dyn->time_step());
    return;
  }
  const double h = m.dyn->time_step();
  m.carry += seconds;
  // Whole steps only; the tolerance makes e.g. 1/60 s exactly 4 steps of
  // 1/240 s instead of 3 now and 5 later through rounding.
  const int64_t n = static_cast<int64_t>(std::floor(m.carry / h + 1e-6));
  m.carry = std::max(0.0, m.carry - static_cast<double>(n) * h);
  const auto& t = m.target;
  Field g;
  bool stepped = false;
  for (int64_t i = 0; i < n; ++i) {
    m.jaw.Step(t[kJawOpen], kJawOmega, h);
    for (int e = 0; e < 2; ++e) {
      m.blink[e].Step(t[e == 0 ? kUpperEyelidL : kUpperEyelidR], kLidOmega, h);
      m.squint[e].Step(t[e == 0 ? kOrbicularisOculiL : kOrbicularisOculiR], kLidOmega, h);
    }
    m.Drive(m.State(), &g);
    m.dyn->Step(g, m.force);
    ++m.steps;
    stepped = true;
  }
  if (!stepped) return;
  if (t.isZero() && m.jaw.x == 0 && m.blink[0].x == 0 && m.blink[1].x == 0 && m.squint[0].x == 0 &&
      m.squint[1].x == 0) {
    m.dyn->SnapToRest(1e-6, 1e-5);
  }
  m.mesh_stale = true;
}

void FaceModel::Settle(const MotorVector& y) {
  Impl& m = *impl_;
  SetActivations(y);
  const Kinematics k = Impl::SettledState(m.target);
  m.jaw.Set(k.jaw);
  for (int e = 0; e < 2; ++e) {
    m.blink[e].Set(k.blink[e]);
    m.squint[e].Set(k.squint[e]);
  }
  Field g;
  m.Drive(k, &g);
  m.dyn->Settle(g, m.force);
  m.carry = 0;
  m.mesh_stale = true;
}

const FaceMesh& FaceModel::mesh() const {
  if (impl_->mesh_stale) impl_->UpdateMesh();
  return impl_->mesh;
}
const FaceMesh& FaceModel::rest_mesh() const { return impl_->geo.mesh; }
double FaceModel::time_step() const { return impl_->dyn->time_step(); }
const FaceGeometry& FaceModel::geometry() const { return impl_->geo; }
const std::vector<VertexLabel>& FaceModel::labels() const { return impl_->geo.labels; }
const MotorVector& FaceModel::activations() const { return impl_->target; }
double FaceModel::simulated_time() const {
  return static_cast<double>(impl_->steps) * impl_->dyn->time_step();
}

std::vector<Eigen::Vector3f> FaceModel::MuscleDisplacementField(int control) const {
  MIMIC_CHECK(control >= 0 && control < kNumMuscles);
  const Impl& m = *impl_;
  MotorVector y = MotorVector::Zero();
  y[control] = 1.f;
  const Kinematics k = Impl::SettledState(y);
  Field g;
  m.Drive(k, &g);
  const Field u = m.dyn->Solve(g + m.Force(y));
  std::vector<Eigen::Vector3f> p;
  m.Positions(u, k, &p);
  for (size_t v = 0; v < p.size(); ++v) p[v] -= m.geo.mesh.positions[v];
  return p;
}

}  // namespace mimic
