// SenderPipeline: the sender's work on one frame — frame in, the encoded
// bundles and a report of the frame out (paper §2–4):
//
//   Frame ─► Tracker ─ PerceptualState (view scores X) ─► Mapper ─ Y ─► smoothing ─► MotorStream ─►
//   bundles
//                 └─ OnTracked stages        OnMapped stages ┘              (easing, new-session
//                 intra,
//                                                                            BeforeEncode stages,
//                                                                            encoder)
//
// A frame is mapped only while the tracker's confidence is at or above its
// lost threshold (the tracker still reports the face for a few frames
// after it has gone); otherwise the MotorStream holds and then eases. The
// pipeline keeps the totals that become SenderStats.
//
// Hooking in: AddStage(stage) with a FrameStage (frame_stage.h) — OnTracked
// and AfterFrame for online view learning (OnlineViewsStage), OnMapped for
// a blend into the mapper's output (TeacherBlendStage), BeforeEncode for a
// per-control filter in front of the encoder. The smoothing filter
// (options.smoothing, sender/map/activation_filter.h) runs on the mapped
// frames after the OnMapped stages: it calms the tracker's jitter, not the
// held or eased frames of a lost face (the easing ends exactly at
// neutral). No threads, sockets or pacing here: the
// Sender loop (sender.h) and the tests call Process.
//
// Units: times in microseconds on `clock`; fps in frames/s.
// Thread-safety: not thread-safe; one owner calls Process.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "common/base/clock.h"
#include "common/base/status.h"
#include "common/codec/motor_codec.h"
#include "sender/capture/frame.h"
#include "sender/map/activation_filter.h"
#include "sender/map/mapper.h"
#include "sender/pipeline/frame_stage.h"
#include "sender/pipeline/motor_stream.h"
#include "sender/pipeline/sender_stats.h"
#include "sender/track/tracker.h"

namespace mimic {

struct SenderPipelineOptions {
  double fps = 30.0;              // the input's frame rate: the stream's frame interval
  int64_t frames_per_bundle = 1;  // 1..30
  int64_t intra_period = kStreamIntraPeriodFrames;  // frames between intra frames, 1..3600
  FaceLossEasingOptions easing{5, 500'000};
  // The per-control filter on mapped frames (--smoothing; strength 0 = off).
  ActivationFilterOptions smoothing{FilterKind::kOneEuro, kDefaultSmoothing};
};

struct SenderFrameReport {
  int64_t index = 0;   // frames processed before this one
  double media_s = 0;  // index / fps: the frame's time in the input
  PerceptualState state;
  bool mapped = false;     // a usable face, mapped
  MotorStreamStep step;    // the encoded frame, its bundles, face changes
  Micros analysis_us = 0;  // tracking, mapping, stages, easing
  Micros wait_us = 0;      // stages blocked on their own workers (not analysis)
};

class SenderPipeline {
 public:
  // kInvalidArgument naming the flag (--bundle, --intra-period) for a bad
  // option.
  static Status Validate(const SenderPipelineOptions& options);
  // Validate()s first. `tracker` must not be null.
  static StatusOr<std::unique_ptr<SenderPipeline>> Create(std::unique_ptr<Tracker> tracker,
                                                          Mapper mapper,
                                                          SenderPipelineOptions options,
                                                          const Clock& clock);

  // Owned; run in the order added (frame_stage.h).
  void AddStage(std::unique_ptr<FrameStage> stage);

  // One frame; `session_generation` is the link's (0 without one). A
  // tracker or OnTracked stage error is returned.
  StatusOr<SenderFrameReport> Process(const Frame& frame, uint64_t session_generation);
  // The last, short bundle, if frames are pending.
  std::optional<EncodedBundle> Flush() { return stream_.Flush(); }

  SenderStats stats() const;
  const Tracker& tracker() const { return *tracker_; }
  Tracker& tracker() { return *tracker_; }
  const Mapper& mapper() const { return mapper_; }
  const SenderPipelineOptions& options() const { return options_; }
  uint32_t frame_interval_us() const { return frame_interval_us_; }

 private:
  SenderPipeline(std::unique_ptr<Tracker> tracker, Mapper mapper, SenderPipelineOptions options,
                 const MotorCodecConfig& codec, const Clock& clock);

  std::unique_ptr<Tracker> tracker_;
  Mapper mapper_;
  SenderPipelineOptions options_;
  uint32_t frame_interval_us_;
  const Clock& clock_;
  ActivationFilter smoothing_;
  MotorStream stream_;
  std::vector<std::unique_ptr<FrameStage>> stages_;
  int64_t frames_ = 0;
  int64_t found_ = 0;
  double analysis_us_total_ = 0;
  double analysis_cpu_us_total_ = 0;
  double wait_us_total_ = 0;
  // Frames by wall analysis time, 10 µs bins; the last bin holds 50 ms and over.
  std::vector<int64_t> analysis_histogram_ = std::vector<int64_t>(5000, 0);
};

}  // namespace mimic
