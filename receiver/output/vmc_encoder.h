// VmcEncoder: one rendered frame as the VMC protocol's OSC messages (the
// Virtual Motion Capture protocol that VSeeFace, Warudo, VMagicMirror and
// three-vrm's VMC receivers read), encoded by liblo. Per frame, in order:
//
//   /VMC/Ext/Root/Pos  s"root" f px py pz  f qx qy qz qw   (identity)
//   /VMC/Ext/Bone/Pos  s"Head" f px py pz  f qx qy qz qw   (the head pose)
//   /VMC/Ext/Blend/Val s name  f value                       (one per shape, [0, 1])
//   /VMC/Ext/Blend/Apply
//   /VMC/Ext/OK        i 1 (model loaded)  i 3 (calibrated)  i 0  i tracking (1 playing, 0 not)
//   /VMC/Ext/T         f seconds since the first frame
//
// A frame is one OSC bundle; as 52 ARKit values do not fit one UDP payload
// under kMaxVmcDatagramBytes, it is split into consecutive bundles that share
// the frame's timetag, each under that size, Apply, OK and T in the last.
//
// The head pose (motor_set.h) in Unity's left-handed frame (x right, y up,
// z forward; the avatar faces +z): the rotation is Euler Z, X, Y as Unity
// composes it, q = q_y(-yaw) q_x(pitch) q_z(-roll), so a turn or tilt to
// the subject's left turns the avatar to its left; the position is the
// head's offset in metres from where it was calibrated, assuming the
// camera sees a kViewWidthM-wide field at the face: x = -tx * width,
// y = -ty * width * 3/4, z = kViewDistanceM * (1 - 1/scale).
//
// Thread-safety: not thread-safe; one owner.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "common/base/clock.h"
#include "common/motor/motor_set.h"
#include "receiver/avatar/blendshape_map.h"

namespace mimic {

inline constexpr size_t kMaxVmcDatagramBytes = 1200;
inline constexpr int kVmcDefaultPort = 39539;
inline constexpr float kViewWidthM = 0.6f;
inline constexpr float kViewDistanceM = 0.6f;

struct VmcPose {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();  // metres, Unity frame
  Eigen::Quaternionf rotation = Eigen::Quaternionf::Identity();
};
// The head bone's pose for a motor vector (see above); unit quaternion.
VmcPose HeadPose(const MotorVector& y);

// An OSC time tag: seconds since 1900 in the high 32 bits, the fraction in
// the low ones.
using OscTimeTag = uint64_t;
// Now, on the wall clock.
OscTimeTag OscTimeTagNow();

class VmcEncoder {
 public:
  // Fits the blendshape map on the default face (FitBlendshapeMap).
  explicit VmcEncoder(BlendshapeNames names);

  // The frame's OSC bundles, serialised, in send order.
  std::vector<std::string> Encode(const MotorVector& y, bool tracking, Micros since_start_us,
                                  OscTimeTag tag) const;

  const BlendshapeMap& map() const { return map_; }

 private:
  BlendshapeMap map_;
};

}  // namespace mimic
