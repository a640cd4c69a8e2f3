// Mapper: perceptual state X → motor state Y (paper §5–6). One RBF
// interpolator per perceptual region; how they are wired is the coupling:
//
//   full face  — one interpolator reads the full-face region's view scores
//                and drives all 24 face controls (paper Fig. 2). Simple and
//                robust for a few whole-face expressions, but it cannot
//                express what it was not shown: trained on both eyes open /
//                both closed, a wink half-closes both lids (paper §6).
//   decoupled  — (default) each region's interpolator drives only its own
//                subset of Y (paper Fig. 3a): left eye → upper_eyelid_l +
//                orbicularis_oculi_l, right eye → the same on the right,
//                left brow → frontalis_inner_l, frontalis_outer_l,
//                corrugator_l, right brow likewise, mouth → every
//                Region::kMouth control (jaw and mouth muscles). The
//                full-face region then drives nothing.
//
// Head pose (kHeadTx..kHeadRoll) comes from the tracker's face transform
// (PerceptualState::face, pixels) converted to the motor vector's units
// (tx, ty fractions of the image size from its centre; scale relative to the
// calibrated face; roll radians clockwise); yaw and pitch are not estimated
// and stay neutral unless an interpolator drives them. Every output goes through ClampToRange, so Y is always
// finite and within range. Controls no interpolator drives stay neutral.
//
// Units: X unitless scores in [-1, 1]; Y activations in [0, 1].
//
// Thread-safety: a value; Map() is const and safe from any thread.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "common/base/status.h"
#include "common/motor/motor_set.h"
#include "sender/map/rbf.h"
#include "sender/track/perceptual_state.h"

namespace mimic {

// FaceRegion (sender/track/perceptual_state.h) names the perceptual
// regions; mimic.profile.RegionKind is the same list plus one.
StatusOr<FaceRegion> ParseFaceRegion(const std::string& name);

enum class Coupling : uint8_t { kDecoupled, kFullFace };
const char* CouplingName(Coupling coupling);

// The controls a region's interpolator drives under `coupling`, ascending.
std::vector<int> RegionOutputs(FaceRegion region, Coupling coupling);

// Whether an interpolator may drive `control`: a face control, or head yaw
// or pitch, which the tracker's face transform does not measure (a
// landmark-taught profile reads them from the full-face views' scores).
bool IsInterpolatedControl(int control);

// Head pose controls from the tracker's face transform: writes kHeadTx..
// kHeadRoll of *y (tx, ty relative to the image centre as fractions of the
// image size; zero when the image size is unknown).
void PoseFromState(const PerceptualState& state, MotorVector* y);

// A region's interpolator and the motor-vector indices of its outputs (in
// the order of the interpolator's output columns).
struct RegionInterpolator {
  FaceRegion region = FaceRegion::kFace;
  std::vector<int> outputs;
  Rbf rbf;
};

class Mapper {
 public:
  Mapper() = default;

  // Validates: every interpolator fitted, outputs.size() == output_dim,
  // every output IsInterpolatedControl, no control driven twice, at most one
  // interpolator per region; under kFullFace only FaceRegion::kFace.
  static StatusOr<Mapper> Create(Coupling coupling, std::vector<RegionInterpolator> regions);

  // Y for one frame. A region whose scores are empty leaves its controls
  // neutral; scores of the wrong size are refused (kInvalidArgument) —
  // tracker and profile disagree about the number of views. When the face
  // is not found the scores mean nothing: kUnavailable, *y untouched, so
  // the caller holds (or eases out) the last good frame.
  Status Map(const PerceptualState& state, MotorVector* y) const;
  // Face controls only, from the scores alone (no pose, no face_found
  // check): what calibration and tests evaluate.
  Status MapScores(const std::array<Eigen::VectorXf, kNumFaceRegions>& x, MotorVector* y) const;

  Coupling coupling() const { return coupling_; }
  const std::vector<RegionInterpolator>& regions() const { return regions_; }
  // The interpolator of `region`, or nullptr.
  const RegionInterpolator* Find(FaceRegion region) const;

 private:
  Coupling coupling_ = Coupling::kDecoupled;
  std::vector<RegionInterpolator> regions_;
};

}  // namespace mimic
