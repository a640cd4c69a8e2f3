// Muscles of the face after Waters (1987), "A Muscle Model for Animating
// Three-Dimensional Facial Expression", SIGGRAPH '87, in the form given in
// Parke & Waters, "Computer Facial Animation" (1996), ch. 7. Each motor
// control (common/motor/motor_set.h) owns zero or more muscle elements;
// the face's skin dynamics turns their displacement fields into forces.
// Lengths in mm, angles in rad, activations in [0, 1].
//
// Linear muscle: bony attachment v1, skin insertion v2, zone half-angle w,
// fall-off start radius Rs = |v2 - v1| and finish radius Rf. For a skin
// point p with D = |p - v1| and mu = angle(p - v1, v2 - v1):
//     A(p) = cos(mu / w * pi/2)                     if mu < w, else 0
//     R(p) = cos((1 - D / Rs) * pi/2)               if D <= Rs
//            cos((D - Rs) / (Rf - Rs) * pi/2)       if Rs < D <= Rf, else 0
//     d(p) = a * k * A(p) * R(p) * (v1 - p) / D
// so the skin is drawn toward the bone, most at the insertion and not at
// all at the origin or beyond Rf. k is the displacement (mm) at a = 1
// before the tissue spreads it.
//
// Sphincter (orbicularis oris, orbicularis oculi): elliptical, centre c,
// semi-axes (lx, ly) in the face plane. With (dx, dy) = p - c and
// rho = sqrt((dx/lx)^2 + (dy/ly)^2) < 1 and f = cos(rho * pi/2):
//     d(p) = a * f * ( -kx * dx / lx, -ky * dy / ly, kz * f )
// i.e. points are drawn toward the centre line (zero at the centre and at
// the rim) and, for kz > 0, pushed forward (pucker).
//
// We remove the component of the linear and in-plane sphincter motion
// along the rest surface normal: Waters' vector points into the bone, but
// skin slides over the skull rather than sinking into it. The sphincter's
// forward push is added after that projection: protrusion is the tissue
// itself moving out, and projecting it onto the lips' tilted surfaces
// would turn it into sliding that parts the lips (upper lip up, lower lip
// down), which a pucker does not do.
//
// Bulge (the soft tissue a contracting muscle bunches up, e.g. the malar
// fat pad that zygomatic major heaps onto the cheekbone in a smile: the
// "apple" of the cheek, FACS AU6+12, Ekman & Friesen 1978): an elliptical
// pad, centre c, semi-axes (lx, ly); with rho as for the sphincter and
// g = cos(rho * pi/2)^2,
//     d(p) = a * g * ( h * n(p) + l * y_hat )
// where n is the rest surface normal: the skin is pushed out by up to h mm
// and lifted by up to l mm. This part is added after the normal
// projection above (it is the normal motion the projection removes from
// Waters' vector, put back where the tissue really thickens).
//
// Thread-safety: plain values and pure functions.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "common/face/face_geometry.h"
#include "common/motor/motor_set.h"

namespace mimic {

struct LinearMuscle {
  Eigen::Vector3f origin;     // v1, on bone
  Eigen::Vector3f insertion;  // v2, in the skin
  float zone = 0.35f;         // w, half-angle of the zone of influence
  float finish_extra = 10.f;  // Rf - Rs, mm
  float gain = 10.f;          // k, mm at full activation
};

struct SphincterMuscle {
  Eigen::Vector3f centre;
  float semi_x = 20.f, semi_y = 15.f;
  float gain_x = 10.f, gain_y = 10.f;  // mm toward the centre line
  float gain_forward = 0.f;            // mm of protrusion
  float min_z = -1e9f;                 // acts only on points in front of this
};

struct BulgePad {
  Eigen::Vector3f centre;
  float semi_x = 15.f, semi_y = 12.f;
  float outward = 0.f;  // h, mm along the rest normal at a = 1
  float lift = 0.f;     // l, mm upward at a = 1
};

// The muscle elements one control drives (both sides for a midline control
// such as depressor_labii_inferioris).
struct MuscleSet {
  // Which lip the elements may move: lip muscles insert into one lip only,
  // not across the mouth opening (jaw weight >= 0.5 means lower lip side).
  enum class Lip : uint8_t { kAny, kUpper, kLower } lip = Lip::kAny;
  std::vector<LinearMuscle> linear;
  std::vector<SphincterMuscle> sphincter;
  std::vector<BulgePad> bulge;
  bool empty() const { return linear.empty() && sphincter.empty() && bulge.empty(); }
};

// Muscles for every face control, placed from the landmarks (so they follow
// the conformation). Jaw and upper eyelid controls are kinematic and have
// no muscle elements here; orbicularis oculi has both a sphincter and a
// kinematic lid part (face_model.cc).
std::array<MuscleSet, kNumMuscles> BuildMuscles(const FaceLandmarks& landmarks);

// Moves each linear muscle's insertion onto the skin of `geometry` (1 mm
// under the surface point with the nearest x, y) and its origin 5 mm under
// the surface where there is skin over it, so the muscles follow the
// surface whatever the conformation.
void AttachMusclesToSurface(const FaceGeometry& geometry, std::array<MuscleSet, kNumMuscles>* sets);

// Waters displacement of point p at unit activation.
Eigen::Vector3f LinearDisplacement(const LinearMuscle& m, const Eigen::Vector3f& p);
// The sphincter's in-plane part (toward the centre line) and its forward
// part (protrusion), which the caller treats differently (above).
Eigen::Vector3f SphincterDisplacement(const SphincterMuscle& m, const Eigen::Vector3f& p);
Eigen::Vector3f SphincterProtrusion(const SphincterMuscle& m, const Eigen::Vector3f& p);
// Waters part of the set that slides over the skull (linear + in-plane
// sphincter; normal projection is the caller's).
Eigen::Vector3f MuscleSetDisplacement(const MuscleSet& set, const Eigen::Vector3f& p);
// The set's protrusion (sphincters' forward push), added after projection.
Eigen::Vector3f ProtrusionDisplacement(const MuscleSet& set, const Eigen::Vector3f& p);
// Bulge part of the set at p with rest normal n, at unit activation.
Eigen::Vector3f BulgeDisplacement(const MuscleSet& set, const Eigen::Vector3f& p,
                                  const Eigen::Vector3f& n);

}  // namespace mimic
