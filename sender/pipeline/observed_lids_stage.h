// ObservedLidsStage: the upper lids from the landmark observer on every
// frame — the measured alternative the real-faces issue asks for where the
// views fall short (docs/perception.md "The lids from the landmarks").
//
// The eye windows' views read the lids only as far as the calibration
// showed them: a person who did not blink in its 12 s (cap12) gets no
// closed-eye view, and a blink (3–5 frames) is too brief for the views
// learned during the call. The observer (dlib's 68 points, the same one
// that teaches the calibration) reads each eye's aspect ratio on every
// frame, and EyeAperture turns it into that eye's lid for this person.
//
// Timing: the frame goes to the observer's own thread when it arrives
// (OnFrame), so the detector runs beside the tracker; OnMapped waits for
// this frame's landmarks up to `wait` (the loop is idle until the next
// frame anyway), and that wait is reported apart from analysis time. When
// they are late, the lids are the views' read-out now plus the observer's
// correction on the last observed frame (at most kMaxAgeFrames old):
//
//   lid_t = views_t + (observed_k − views_k)
//
// and with no recent observation (no face found, the worker behind) the
// views' read-out alone.
//
// Thread-safety: as FrameStage.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>

#include "sender/observe/eye_aperture.h"
#include "sender/observe/frame_observer.h"
#include "sender/pipeline/frame_stage.h"

namespace mimic {

struct ObservedLidsStats {
  int64_t on_time = 0;     // frames whose own landmarks set the lids
  int64_t late = 0;        // frames corrected from an earlier frame's
  int64_t views_only = 0;  // frames left to the views
};

class ObservedLidsStage final : public FrameStage {
 public:
  static constexpr int64_t kMaxAgeFrames = 3;

  ObservedLidsStage(std::unique_ptr<FrameObserver> observer, EyeAperture aperture,
                    std::chrono::microseconds wait);

  void OnFrame(const Frame& frame) override;
  void OnMapped(const Frame& frame, const PerceptualState& state, MotorVector* y) override;
  Micros TakeWaitMicros() override;

  ObservedLidsStats stats() const { return stats_; }
  // The closing log line: frames on time, late, left to the views.
  void LogSummary() const;
  FrameObserverStats observer_stats() const { return observer_->stats(); }

 private:
  struct ViewsLids {
    int64_t index = -1;
    float left = 0, right = 0;
  };
  std::unique_ptr<FrameObserver> observer_;
  EyeAperture aperture_;
  std::chrono::microseconds wait_;
  std::array<ViewsLids, 8> history_{};  // the views' lids of recent frames
  Micros waited_us_ = 0;
  ObservedLidsStats stats_;
};

}  // namespace mimic
