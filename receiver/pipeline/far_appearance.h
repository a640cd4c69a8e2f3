// FarAppearance: the far face becomes the person once their appearance
// (common/appearance) has come through the session — parsed and checked
// against its limits, the head rebuilt with their conformation and the
// texture made for it, on a thread of its own (a few hundred ms of work
// the render loop does not wait for) — and cross-fades in from the
// generic face over kFadeUs. Anything that fails the limits is refused
// with one log line and counted; the generic face stays.
//
//   NetworkSource::TakeAppearance ─► Begin ─► (builder thread)
//   each frame: Poll ─► FaceModel(conformation), FrameSink::SetAppearance
//               Weight(now) → FaceFrame::appearance_weight; Shown(now)
//
// A session whose sender offers none returns the face to the generic one;
// the same appearance again (a reconnect) changes nothing.
//
// Units: microseconds on the receiver's clock.
// Thread-safety: not thread-safe; the render loop's thread (the builder
// shares nothing with it but the future it fills).
#pragma once

#include <future>
#include <optional>
#include <string>

#include "common/base/clock.h"
#include "common/base/status.h"
#include "common/face/face_model.h"
#include "common/render/face_texture.h"
#include "common/transport/receiver_session.h"
#include "common/transport/receiver_stats.h"
#include "receiver/pipeline/frame_sink.h"

namespace mimic {

class FarAppearance {
 public:
  static constexpr Micros kFadeUs = 600'000;

  FarAppearance() = default;
  ~FarAppearance();  // waits for a build in progress
  FarAppearance(const FarAppearance&) = delete;
  FarAppearance& operator=(const FarAppearance&) = delete;

  // Starts building `a` (empty bytes: back to the generic face). A newer
  // one replaces a build not yet applied.
  void Begin(ReceivedAppearance a);
  // Blocks until a build in progress has finished (the next Poll applies
  // it): an offline replay waits, a call never does.
  void WaitForBuild() const;
  // Applies a finished build at `now`: the person's head into `face`
  // (settled at `current`, the activations being shown) and their texture
  // into `sink`. Returns the appearance when it was newly shown, nullopt
  // otherwise (nothing finished, the same one again, or refused: counted,
  // logged, `face` and `sink` untouched). A sink's error is returned.
  StatusOr<std::optional<ReceivedAppearance>> Poll(Micros now, const MotorVector& current,
                                                   FaceModel* face, FrameSink* sink);
  // The person's share of the frame drawn at `now`, 0..1.
  float Weight(Micros now) const;
  // A frame was shown at `now` (the first with the person sets ready_ms).
  void Shown(Micros now);
  void Fill(ReceiverStats* stats) const;
  // Whether the person's face (not the generic one) is drawn.
  bool showing() const { return showing_; }

 private:
  struct Built {
    ReceivedAppearance source;
    Status status;  // not OK: refused
    std::optional<FaceModel> face;
    FaceTexture texture;
    double build_ms = 0;
  };
  static Built Build(ReceivedAppearance a);

  std::future<Built> pending_;
  std::optional<ReceivedAppearance> queued_;  // came while a build ran
  bool showing_ = false;
  BlobHash hash_{};
  std::string state_ = "none";
  uint64_t bytes_ = 0;
  bool from_cache_ = false;
  Micros session_open_us_ = 0;
  Micros fade_start_us_ = 0;
  double ready_ms_ = -1;
  uint64_t refused_ = 0;
};

}  // namespace mimic
