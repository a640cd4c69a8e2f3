// PlayoutPipeline: the receiver's stages between the transport and the face,
// JitterBuffer → BundleDecoder → Playout, behind one mutex so the io thread
// can push bundles while the render thread pulls motor vectors.
//
// NetworkSource (receiver/pipeline/network_source.h) wires it to a link:
//   link->set_bundle_handler([&](EncodedBundle&& b, Micros t) { pipe.PushBundle(std::move(b), t);
//   }); link->set_event_handler([&](const SessionEvent& e, Micros t) { pipe.OnSessionEvent(e, t);
//   });
//   ... render loop: RenderedFrame f = pipe.Render(clock.NowMicros());
//       face.SetActivations(f.motor); face.Step(dt);
//   link->SetPlayoutCounters(pipe.counters());   // before each render
//
// Resynchronisation: after a gap (JitterBuffer) or a failed decode, bundles
// are skipped (frames_undecodable) until one with starts_with_intra; the
// decoder is Reset() before it. The clock used for PushBundle's arrival and
// Render's `now` must be the same (the link's clock).
//
// Thread-safety: every method is safe from any thread; each holds the lock
// for the duration of one decode at most (microseconds).
#pragma once

#include <memory>
#include <mutex>
#include <vector>

#include "common/transport/counters.h"
#include "common/transport/session_types.h"
#include "receiver/playout/bundle_decoder.h"
#include "receiver/playout/jitter_buffer.h"
#include "receiver/playout/playout.h"

namespace mimic {

class PlayoutPipeline {
 public:
  PlayoutPipeline(std::unique_ptr<BundleDecoder> decoder, JitterBufferConfig jitter = {},
                  PlayoutConfig playout = {});

  // True when the bundle made a new frame playable (what a render on
  // arrival waits for; copies and repeats of what came already do not).
  bool PushBundle(EncodedBundle bundle, Micros arrival_us);
  // kConnected / kPeerRestarted start afresh; kPeerLost / kClosedByPeer
  // ease the face to neutral.
  void OnSessionEvent(const SessionEvent& event, Micros now);
  RenderedFrame Render(Micros now);
  // Voice: the audio's playout offset (AudioPlayout::offset_us). The face
  // is played at least this far behind capture, so it meets its sound; it
  // is never the audio that waits for the face. 0 = no voice.
  void set_min_offset_us(Micros offset);

  // Jitter buffer counters plus frames_undecodable.
  Counters counters() const;
  // The jitter allowance added to the transit (0 in PlayoutMode::kLatest).
  Micros playout_delay_us() const;
  // The fastest recent capture → arrival transit.
  Micros transit_base_us() const;
  // Held bundles and frames, for tests that memory stays bounded.
  size_t buffered_bundles() const;
  size_t buffered_frames() const;

 private:
  // Returns whether any frame went to the playout.
  bool DrainLocked(Micros now);

  mutable std::mutex mu_;
  std::unique_ptr<BundleDecoder> decoder_;
  JitterBuffer jitter_;
  Playout playout_;
  bool need_intra_ = true;
  Micros min_offset_ = 0;
  uint64_t undecodable_ = 0;
  std::vector<ReleasedBundle> released_;
  std::vector<MotorFrame> frames_;
};

}  // namespace mimic
