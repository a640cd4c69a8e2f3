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
// Head pose (kHeadTx..kHeadRoll) is copied from the tracker's face
// transform; yaw and pitch are not estimated and stay neutral. Every output
// goes through ClampToRange, so Y is always finite and within range.
// Controls no interpolator drives stay at their neutral value.
//
// Units: X unitless scores in [-1, 1]; Y activations in [0, 1]; pose as in
// common/motor/motor_set.h (tx, ty fractions of the image size, scale
// relative to the calibrated face size, roll radians clockwise).
//
// Thread-safety: a value; Map() is const and safe from any thread.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "common/base/status.h"
#include "common/motor/motor_set.h"
#include "sender/map/rbf.h"

namespace mimic {

// The perceptual regions, one correlation network each (same order and
// meaning as mimic.profile.RegionKind minus one).
enum class FaceRegion : uint8_t { kFullFace, kLeftEye, kRightEye, kLeftBrow, kRightBrow, kMouth };
inline constexpr int kNumFaceRegions = 6;
const char* FaceRegionName(FaceRegion region);
StatusOr<FaceRegion> ParseFaceRegion(const std::string& name);

enum class Coupling : uint8_t { kDecoupled, kFullFace };
const char* CouplingName(Coupling coupling);

// The controls a region's interpolator drives under `coupling`, ascending.
std::vector<int> RegionOutputs(FaceRegion region, Coupling coupling);

// The rigid face transform, as the tracker reports it.
struct FacePose {
  float tx = 0;     // face centre − image centre, fraction of image width
  float ty = 0;     // fraction of image height
  float scale = 1;  // relative to the calibrated face size
  float roll = 0;   // radians, clockwise in the image
};

// One frame's perceptual state as the mapper needs it: each region's view
// scores (empty when the region is not tracked) and the face transform.
struct MapperInput {
  std::array<Eigen::VectorXf, kNumFaceRegions> scores;
  FacePose pose;
};

// A region's interpolator and the motor-vector indices of its outputs (in
// the order of the interpolator's output columns).
struct RegionInterpolator {
  FaceRegion region = FaceRegion::kFullFace;
  std::vector<int> outputs;
  Rbf rbf;
};

class Mapper {
 public:
  Mapper() = default;

  // Validates: every interpolator fitted, outputs.size() == output_dim,
  // indices < kNumMuscles, no control driven twice, at most one
  // interpolator per region; under kFullFace only the full-face region.
  static StatusOr<Mapper> Create(Coupling coupling, std::vector<RegionInterpolator> regions);

  // Y for one frame. A region whose scores are empty leaves its controls
  // neutral; scores of the wrong size are refused (kInvalidArgument) —
  // tracker and profile disagree about the number of views.
  Status Map(const MapperInput& input, MotorVector* y) const;

  Coupling coupling() const { return coupling_; }
  const std::vector<RegionInterpolator>& regions() const { return regions_; }
  // The interpolator of `region`, or nullptr.
  const RegionInterpolator* Find(FaceRegion region) const;

 private:
  Coupling coupling_ = Coupling::kDecoupled;
  std::vector<RegionInterpolator> regions_;
};

}  // namespace mimic
