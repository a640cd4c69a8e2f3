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
// We remove the component of d along the rest surface normal: Waters'
// vector points into the bone, but skin slides over the skull rather than
// sinking into it.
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

// The muscle elements one control drives (both sides for a midline control
// such as depressor_labii_inferioris).
struct MuscleSet {
  // Which lip the elements may move: lip muscles insert into one lip only,
  // not across the mouth opening (jaw weight >= 0.5 means lower lip side).
  enum class Lip : uint8_t { kAny, kUpper, kLower } lip = Lip::kAny;
  std::vector<LinearMuscle> linear;
  std::vector<SphincterMuscle> sphincter;
  bool empty() const { return linear.empty() && sphincter.empty(); }
};

// Muscles for every face control, placed from the landmarks (so they follow
// the conformation). Jaw and upper eyelid controls are kinematic and have
// no muscle elements here; orbicularis oculi has both a sphincter and a
// kinematic lid part (face_model.cc).
std::array<MuscleSet, kNumMuscles> BuildMuscles(const FaceLandmarks& landmarks);

// Waters displacement of point p at unit activation.
Eigen::Vector3f LinearDisplacement(const LinearMuscle& m, const Eigen::Vector3f& p);
Eigen::Vector3f SphincterDisplacement(const SphincterMuscle& m, const Eigen::Vector3f& p);
Eigen::Vector3f MuscleSetDisplacement(const MuscleSet& set, const Eigen::Vector3f& p);

}  // namespace mimic
