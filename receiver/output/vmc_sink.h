// VmcSink: the receiver's frames as VMC over OSC (vmc_encoder.h) to a
// VmcOut — UDP to a VMC receiver (VSeeFace, Warudo, three-vrm, oscdump),
// or a recording file for offline use. Frames go out from the first played
// frame on, as the receiver's video files start, so the output lines up
// with the sender's input.
//
// Recording format (docs/avatars.md): the OSC 1.0 stream framing, as OSC
// over TCP or a capture of the UDP stream would be — every datagram as a
// 4-byte big-endian length and the OSC bundle; each bundle carries its
// frame's time tag. Written to FILE.tmp and renamed over FILE on Close, so
// FILE is never half a recording.
//
// Thread-safety: not thread-safe; the render loop's thread.
#pragma once

#include <cstdio>
#include <memory>
#include <string>

#include "common/base/status.h"
#include "receiver/output/vmc_encoder.h"
#include "receiver/pipeline/frame_sink.h"

namespace mimic {

// Where a sink's datagrams go.
class DatagramOut {
 public:
  virtual ~DatagramOut() = default;
  virtual Status Write(const std::string& datagram) = 0;
  virtual Status Close() { return Status::Ok(); }
};

// UDP datagrams to a numeric HOST[:PORT] (`default_port` when none is
// given); `flag` names the option in errors.
StatusOr<std::unique_ptr<DatagramOut>> OpenUdpOut(const std::string& host_port, int default_port,
                                                  const std::string& flag);
// The recording file above.
StatusOr<std::unique_ptr<DatagramOut>> OpenVmcRecording(const std::string& path);

struct VmcStats {
  int64_t frames = 0;
  int64_t datagrams = 0;
  int64_t bytes = 0;
  size_t largest_datagram = 0;
};

class VmcSink final : public FrameSink {
 public:
  VmcSink(BlendshapeNames names, std::unique_ptr<DatagramOut> out);

  Status Show(const FaceFrame& frame) override;
  Status Close() { return out_->Close(); }
  const VmcStats& stats() const { return stats_; }

 private:
  VmcEncoder encoder_;
  std::unique_ptr<DatagramOut> out_;
  bool started_ = false;
  Micros first_slot_us_ = 0;
  VmcStats stats_;
};

}  // namespace mimic
