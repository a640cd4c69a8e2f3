// Receiver: the receiver's pipeline — a BundleSource's played motor
// vectors drive the physically based face (FaceModel), paced by a
// RenderClock, and each rendered instant goes to a FrameSink — with the
// accounting that becomes ReceiverStats: end-to-end latency (capture on the
// sender → frame presented), where it goes, and what the far face did.
//
//   NetworkSource / RecordingSource ─ RenderedFrame ─► FaceModel ─ mesh ─► FrameSink
//
// Run() is the render loop; it sleeps between renders (on the source when
// rendering on arrival) and returns the final stats. mimic-recv calls it
// with the GL sink; tests call it with NullSink.
//
// Units: microseconds on `clock` (the source's clock); fps in frames/s.
// Thread-safety: not thread-safe; Run on one thread (the one owning a GL
// context, if the sink has one). `stop` may be set from any thread.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "common/base/clock.h"
#include "common/base/status.h"
#include "common/transport/receiver_stats.h"
#include "receiver/pipeline/bundle_source.h"
#include "receiver/pipeline/frame_sink.h"
#include "receiver/playout/playout.h"

namespace mimic {

struct ReceiverOptions {
  double fps = 30.0;  // the render rate, and the rate of ticks at a fixed rate
  // Latest-frame playout: one latency sample per frame shown (a repeat
  // shows no new activations), frames replaced unseen counted.
  bool latest_playout = false;
  // Render when a bundle arrives instead of on a fixed tick (latest
  // playout to a window; a file needs the tick).
  bool render_on_arrival = false;
  double duration_s = 0;                // stop after this long; 0 = until the source ends
  // A replay rendered to files offline: the loop never waits, it sets this
  // clock (which must be the receiver's) to each tick in turn, so every
  // tick is rendered once, and a replay's appearance is built before the
  // frame that shows it. The output is then the same on every run,
  // whatever the machine's load. Null: real time. Needs a fixed rate.
  ManualClock* offline_clock = nullptr;
  std::string playout_name = "smooth";  // for the stats

  Micros stats_every_us = 1'000'000;
  Micros status_every_us = 5'000'000;
  // Running stats (final = false), e.g. to rewrite the stats file.
  std::function<void(const ReceiverStats&)> on_stats;
  // A status line now and then.
  std::function<void(const std::string&)> on_status;
  // The sender's appearance once it is shown (not one the cache had):
  // e.g. to keep it in the cache.
  std::function<void(const ReceivedAppearance&)> on_appearance;
  // Every rendered frame and its time since the start (e.g. the
  // expression read-out).
  std::function<void(const RenderedFrame&, Micros since_start_us)> on_frame;
};

class Receiver {
 public:
  // kInvalidArgument for a rate outside (0, 240].
  static Status Validate(const ReceiverOptions& options);

  Receiver(BundleSource& source, FrameSink& sink, const Clock& clock, ReceiverOptions options);
  ~Receiver();
  Receiver(const Receiver&) = delete;
  Receiver& operator=(const Receiver&) = delete;

  // Renders until the source finishes, the sink closes, `stop` becomes
  // true or the duration passes. The stats returned have final = true. A
  // sink error stops the loop and is returned.
  StatusOr<ReceiverStats> Run(const std::atomic<bool>& stop);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mimic
