// Sender: the sender's frame loop — frames from a Source through a
// SenderPipeline to a SenderLink, with the outputs beside the stream (a
// motor recording, the per-frame CSV) and the status lines:
//
//   Source ─ Frame ─► SenderPipeline ─ bundles ─► SenderLink (may be none)
//                          └─ report ─► recording, CSV, on_frame (preview, annotated video)
//
// Pacing: with `realtime`, frames are released on their file timestamps
// against `clock`, so a video behaves like a camera, and a frame's capture
// time is its place on that schedule: a loop that fell behind (a slow
// start, a busy machine) and catches up does not squeeze the times of the
// frames it catches up on, which a receiver plays out by (stamped when
// released, they had run a 1280x720 clip's far face 0.6 s ahead of its
// input for the rest of the call). A source slower than its rate lags the
// schedule by at most kMaxLagUs; beyond that its frames are stamped
// kMaxLagUs before their release. Not realtime, frames go as fast as they are
// processed and a progress bar shows (when the length is known), but a
// frame keeps its source's time (a file's frame index / fps), so the
// smoothing filter, the codec and a recording see the video's own frame
// spacing, not the processing time: from 0 without a link, from the
// clock's time at the start with one (a session's times are on the
// sender's clock). `loop` reopens the input at its end and keeps the media
// clock going (times continue one frame interval after the last). Every
// 5 s a status line: frames, face, analysis time, payload and wire
// bitrate, the link's state and counters.
//
// A receiver that cannot open our Hello (a KeyMismatch, links.h) ends the
// run with kUnavailable saying which side has which passphrase: no frame
// could ever get through.
//
// Run() returns the pipeline's stats once the source ends, max_frames or
// the duration is reached or `stop` is set; the last short bundle has been
// pushed, the link given `linger_s` to deliver it, and the recording and
// CSV written (atomically). A source, tracker or output error stops it and
// is returned; files are then not written.
//
// Units: microseconds on `clock`; seconds where named _s.
// Thread-safety: not thread-safe; Run on one thread. The link is used as
// links.h says (its io thread is the caller's). `stop` may be set from any
// thread or a signal handler.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "common/base/clock.h"
#include "common/base/status.h"
#include "common/transport/links.h"
#include "sender/capture/source.h"
#include "sender/pipeline/sender_pipeline.h"

namespace mimic {

struct SenderOptions {
  bool realtime = true;
  // Play a finite input on repeat: `reopen` opens it again.
  bool loop = false;
  std::function<StatusOr<std::unique_ptr<Source>>()> reopen;
  double duration_s = 0;   // stop after this much wall time; 0 = at the end
  int64_t max_frames = 0;  // stop after this many frames; 0 = all
  double linger_s = 0.5;   // with a link: time for the last bundle to leave
  std::string record;      // write the streamed frames as a motor recording
  std::string csv;         // write the per-frame CSV (frame_csv.h)
  Micros status_every_us = 5'000'000;
  std::function<void(const std::string&)> on_status;
  // Every frame after it is streamed; an error stops the loop.
  std::function<Status(const Frame&, const SenderFrameReport&)> on_frame;
};

class Sender {
 public:
  static constexpr Micros kMaxLagUs = 1'000'000;

  // kInvalidArgument for loop without reopen or a negative duration.
  static Status Validate(const SenderOptions& options);

  // `link` may be null (recording or CSV only). None are owned; all must
  // outlive the Sender.
  Sender(std::unique_ptr<Source> source, SenderPipeline& pipeline, SenderLink* link,
         const Clock& clock, SenderOptions options);

  StatusOr<SenderStats> Run(const std::atomic<bool>& stop);

 private:
  std::string StatusLine(const SenderFrameReport& report, Micros now);

  std::unique_ptr<Source> source_;
  SenderPipeline& pipeline_;
  SenderLink* link_;
  const Clock& clock_;
  SenderOptions options_;
  Micros last_status_ = 0;
  int64_t last_status_bytes_ = 0, last_status_packets_ = 0;
};

}  // namespace mimic
