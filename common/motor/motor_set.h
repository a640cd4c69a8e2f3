// The motor vector: Mimic's contract between sender and receiver.
//
// The paper's motor state Y (§4) is the vector of muscle activations that
// drives the physically based face; we add the rigid head pose so a single
// fixed-size vector describes everything the receiver needs for a frame.
// Every stage (face model, synthetic actor, calibration, mapper, codec, wire
// format) reads the set of controls from this one table.
//
// Conventions
//   - Muscle, jaw and eyelid controls are activations in [0, 1]: 0 = at
//     rest, 1 = full contraction (jaw fully open, lid fully closed).
//   - "Left" and "right" are the subject's own sides: the face's left eye
//     appears on the right of an unmirrored camera image.
//   - Head pose: tx, ty are the face centre's offset from the image centre
//     as a fraction of the image width and height (+x right, +y down);
//     scale is the face size relative to the calibrated size; roll, yaw and
//     pitch are radians (roll +ve = clockwise in the image).
//
// Every control has a region (which part of the face it belongs to, and so
// which perceptual region's interpolator drives it in decoupled mode), a
// side, and a mirror partner: the control with the same role on the other
// side (midline controls are their own partner). Mirror partners are
// mutual and share a region.
//
// The set has a version and an id. The id is an FNV-1a hash of the table's
// canonical text (names, ranges, regions, sides, partners, in order), so
// any change to the table changes the id; the wire handshake and profile
// files carry it, and peers with different ids refuse each other. Changing
// the table means bumping kMotorSetVersion and the protocol version.
//
// Thread-safety: immutable data; safe from any thread.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Core>

namespace mimic {

enum class Region : uint8_t { kBrows, kEyes, kMouth, kHead };
enum class Side : uint8_t { kMidline, kLeft, kRight };

const char* RegionName(Region region);
const char* SideName(Side side);

struct ControlInfo {
  std::string_view name;
  int index;
  float min;
  float max;
  float neutral;  // the value at rest; 0 for muscles, 1 for head scale
  Region region;
  Side side;
  int mirror;  // index of the mirror partner (itself on the midline)
  std::string_view description;
};

// Control indices. The order is part of the protocol.
enum Control : int {
  kJawOpen = 0,
  kZygomaticMajorL,
  kZygomaticMajorR,
  kDepressorAnguliOrisL,
  kDepressorAnguliOrisR,
  kFrontalisInnerL,
  kFrontalisInnerR,
  kFrontalisOuterL,
  kFrontalisOuterR,
  kCorrugatorL,
  kCorrugatorR,
  kLevatorLabiiSuperiorisL,
  kLevatorLabiiSuperiorisR,
  kLevatorLabiiAlaequeNasiL,
  kLevatorLabiiAlaequeNasiR,
  kRisoriusL,
  kRisoriusR,
  kOrbicularisOris,
  kMentalis,
  kDepressorLabiiInferioris,
  kOrbicularisOculiL,
  kOrbicularisOculiR,
  kUpperEyelidL,
  kUpperEyelidR,
  kHeadTx,
  kHeadTy,
  kHeadScale,
  kHeadRoll,
  kHeadYaw,
  kHeadPitch,
  kNumControls
};

// The first kNumMuscles controls are the face's own (muscles, jaw, lids);
// the rest are head pose.
inline constexpr int kNumMuscles = kHeadTx;
inline constexpr int kNumPose = kNumControls - kNumMuscles;
inline constexpr uint32_t kMotorSetVersion = 1;

// A frame's motor state: all controls in table order.
using MotorVector = Eigen::Matrix<float, kNumControls, 1>;

// The table, indexed by Control.
const std::array<ControlInfo, kNumControls>& Controls();
inline const ControlInfo& Info(int index) { return Controls()[index]; }

// The stable id of this table (see header comment).
uint32_t MotorSetId();
// The canonical text the id is hashed from; exposed for tests and docs.
std::string MotorSetCanonicalText();

// Index of the control called `name`, if any.
std::optional<int> FindControl(std::string_view name);

// The rest state: every control at its neutral value.
MotorVector NeutralMotorVector();

// Clamps every control to its range and replaces non-finite values with the
// neutral value. Used on every vector that crosses a trust boundary.
MotorVector ClampToRange(const MotorVector& v);

// True if every value is finite and inside its control's range.
bool IsInRange(const MotorVector& v);

// Swaps left and right: what the face would do if mirrored. Pose is
// mirrored too (tx, roll and yaw change sign).
MotorVector Mirror(const MotorVector& v);

}  // namespace mimic
