// FrameSink: where the receiver's rendered faces go — the GL renderer with
// its window, video file and PNG frames (receiver/output/renderer_sink.h),
// or NullSink for tests and headless measurements — one Show per render.
//
// Units: times in microseconds on the receiver's clock.
// Thread-safety: a sink is used by one thread (the render loop).
#pragma once

#include <cstdint>
#include <string>

#include "common/base/clock.h"
#include "common/base/status.h"
#include "common/face/face_mesh.h"
#include "common/motor/motor_set.h"
#include "common/render/face_texture.h"
#include "receiver/pipeline/bundle_source.h"
#include "receiver/playout/playout.h"

namespace mimic {

// One rendered instant: the face's surface after its physics step, the
// played activations (head pose included: the renderer applies it), and
// the render clock's slot the frame stands for.
struct FaceFrame {
  const FaceMesh& mesh;
  const MotorVector& motor;
  PlayoutState state = PlayoutState::kIdle;
  Micros slot_us = 0;
  // This render's place on a video file's time axis (VideoAxis: the
  // sender's capture time it shows); -1 before the stream first played.
  Micros video_us = -1;
  // A call's state in words ("waiting for the peer on 0.0.0.0:5004",
  // "connected: bob (10.0.0.2:40000)", "peer lost: bob", ...;
  // BundleSource::call_state), "" for a replay.
  std::string call_state;
  CallStatus call;  // the same as parts (phase, peer, address)
  // How much of the sender's own face (SetAppearance) to draw: 0 the
  // generic face .. 1 the person, between them a cross-fade.
  float appearance_weight = 0;
};

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  // Draws, writes or discards the frame. An error stops the receiver.
  virtual Status Show(const FaceFrame& frame) = 0;
  // The person's face for the frames from now on (a texture made for the
  // mesh the frames carry); sinks that draw no face ignore it.
  virtual Status SetAppearance(const FaceTexture&) { return Status::Ok(); }
  // The user closed the window.
  virtual bool ShouldClose() const { return false; }
};

// Discards every frame (and counts them): the receiver's loop without GL.
class NullSink final : public FrameSink {
 public:
  Status Show(const FaceFrame&) override {
    ++frames_;
    return Status::Ok();
  }
  int64_t frames() const { return frames_; }

 private:
  int64_t frames_ = 0;
};

}  // namespace mimic
