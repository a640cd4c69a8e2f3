// ViewerFeedSink: the browser viewer's stream (docs/viewer.md) — per played
// frame one UDP datagram of JSON text to the Janus streaming plugin's data
// port, which Janus relays to every watching browser over a WebRTC data
// channel:
//
//   {"seq": frame number from 0, "t": seconds since the first frame,
//    "w": [ARKit weights in ArkitShapeNames() order, 3 decimals],
//    "pose": [head tx, ty, scale, roll, yaw, pitch] as in motor_set.h}
//
// About 330 bytes a frame. Frames go out from the first played frame on.
//
// Thread-safety: not thread-safe; the render loop's thread.
#pragma once

#include <memory>
#include <string>

#include "receiver/avatar/blendshape_map.h"
#include "receiver/output/vmc_sink.h"
#include "receiver/pipeline/frame_sink.h"

namespace mimic {

inline constexpr int kViewerFeedPort = 5110;  // deploy/janus's mountpoint

// The datagram for one frame (exposed for tests).
std::string ViewerFeedMessage(const BlendshapeMap& map, const MotorVector& y, int64_t seq,
                              Micros since_start_us);

class ViewerFeedSink final : public FrameSink {
 public:
  explicit ViewerFeedSink(std::unique_ptr<DatagramOut> out);

  Status Show(const FaceFrame& frame) override;
  int64_t frames() const { return seq_; }

 private:
  BlendshapeMap map_;
  std::unique_ptr<DatagramOut> out_;
  bool started_ = false;
  Micros first_slot_us_ = 0;
  int64_t seq_ = 0;
};

}  // namespace mimic
