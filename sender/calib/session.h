// Model-driven calibration as a plain state machine (paper §5): a sequence
// of target expressions is shown one after another; for each, a countdown
// (the user gets ready and starts mimicking), then a hold during which the
// frames are recorded with that target's label. The first `settle_s` of a
// hold is not used: the user is still moving into the expression.
//
//   |countdown 0|  hold 0  |countdown 1|  hold 1  | ... | done
//                 ^settle^ recorded
//
// The app owns the clock, the camera and the window: it asks At(t) what to
// show at time t since the start (target, countdown seconds left, progress)
// and LabelFor(t) which target a frame captured at t belongs to.
//
// For a recording, LabelledSegment lists say the same thing after the fact
// ("--segment 0-2s=neutral --segment 3-5s=smile"): frames inside a segment
// get its label.
//
// Units: seconds. Thread-safety: a value; const methods from any thread.
#pragma once

#include <string>
#include <vector>

#include "common/base/status.h"
#include "sender/calib/examples.h"

namespace mimic {

struct LabelledSegment {
  double start_s = 0;
  double end_s = 0;
  std::string label;
};

// Parses "A-Bs=label" or "A-B=label" (seconds, decimals allowed) and
// "A-Bms=label" (milliseconds). Requires 0 ≤ A < B, a non-empty label of
// [A-Za-z0-9_-].
StatusOr<LabelledSegment> ParseSegment(const std::string& text);
// Refuses overlapping segments; returns them sorted by start.
StatusOr<std::vector<LabelledSegment>> CheckSegments(std::vector<LabelledSegment> segments);
// Index of the segment containing t (start ≤ t < end), or -1.
int SegmentAt(const std::vector<LabelledSegment>& segments, double t_s);

struct SessionOptions {
  double countdown_s = 3.0;
  double hold_s = 2.0;
  double settle_s = 0.5;
};

class ModelDrivenSession {
 public:
  enum class Phase { kCountdown, kHold, kDone };
  struct Step {
    Phase phase = Phase::kDone;
    int target = -1;          // being shown (countdown) or held
    double remaining_s = 0;   // of the current phase
    double progress = 1;      // of the whole session, [0, 1]
  };

  static StatusOr<ModelDrivenSession> Create(std::vector<CalibrationTarget> targets,
                                             const SessionOptions& options = {});

  Step At(double t_s) const;
  // Target index whose recorded part contains t, or -1 (countdown, settle,
  // done, t < 0).
  int LabelFor(double t_s) const;
  double duration_s() const;
  // The recorded parts as segments labelled with the target names.
  std::vector<LabelledSegment> Segments() const;

  const std::vector<CalibrationTarget>& targets() const { return targets_; }
  const SessionOptions& options() const { return options_; }

 private:
  std::vector<CalibrationTarget> targets_;
  SessionOptions options_;
};

}  // namespace mimic
