// MotorStream: the sender's policy between the mapper and the wire, for
// one activation vector a frame:
//
//   - face-lost hysteresis and easing (sender/map/face_loss_easing.h): a
//     frame without a usable face holds the last expression; from the 5th
//     such frame in a row the face is lost (reported once, as a
//     FaceChange) and the far face eases to neutral over 0.5 s;
//   - a new session (the receiver joined, restarted or came back after a
//     timeout; SenderSession's generation changed) forces the next bundle
//     to start with an intra frame, or the far side would skip up to an
//     intra period of frames as undecodable (docs/session.md);
//   - BeforeEncode stages (frame_stage.h) see the vector last;
//   - the encoder bundles the frames (intra period, frames per bundle:
//     its configuration).
//
// It takes plain values and returns plain values; the link, sockets and
// pacing are the caller's. mimic-send runs it inside SenderPipeline; the
// loopback and playout tests drive it with a known trajectory.
//
// Units: times in microseconds; stream time of frame n = n × the frame
// interval (what the easing runs on, so a file streamed faster than real
// time eases over the same frames).
// Thread-safety: not thread-safe; one owner calls Push once per frame.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "common/codec/codec_types.h"
#include "sender/map/face_loss_easing.h"
#include "sender/pipeline/frame_encoder.h"
#include "sender/pipeline/frame_stage.h"

namespace mimic {

enum class FaceChange { kNone, kLost, kFoundAgain };

struct MotorStreamStep {
  MotorFrame frame;                    // what was encoded (eased, after the BeforeEncode stages)
  std::vector<EncodedBundle> bundles;  // completed by this frame, in order
  FaceChange face_change = FaceChange::kNone;
  bool forced_intra = false;  // a new session forced an intra frame
};

class MotorStream {
 public:
  // `frame_interval_us` > 0: the stream time of a frame number.
  MotorStream(std::unique_ptr<FrameEncoder> encoder, uint32_t frame_interval_us,
              FaceLossEasingOptions easing = {5, 500'000});

  // Not owned; run in order on every frame's vector. Must outlive the stream.
  void AddStage(FrameStage* stage) { stages_.push_back(stage); }

  // `mapped`: the activations of a frame with a usable face, or nullopt.
  // `session_generation`: the link's current session (0 before any).
  MotorStreamStep Push(uint32_t frame_number, Micros capture_time_us,
                       const std::optional<MotorVector>& mapped, uint64_t session_generation);
  // The pending frames as a short last bundle, if any.
  std::optional<EncodedBundle> Flush() { return encoder_->Flush(); }

  bool face_lost() const { return face_lost_; }
  const FrameEncoder& encoder() const { return *encoder_; }

 private:
  std::unique_ptr<FrameEncoder> encoder_;
  uint32_t frame_interval_us_;
  FaceLossEasing easing_;
  std::vector<FrameStage*> stages_;
  uint64_t session_generation_ = 0;
  bool face_lost_ = false;
};

}  // namespace mimic
