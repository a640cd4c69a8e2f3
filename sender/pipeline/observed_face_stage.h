// ObservedFaceStage: the landmark observer on every frame, for what the
// views read least well — the measured alternative the real-faces issue
// asks for where the views fall short (docs/perception.md "The lids and
// the slow controls from the observer").
//
//   - The upper lids. The eye windows' views read them only as far as the
//     calibration showed them: a person who did not blink in its 12 s
//     (cap12) gets no closed-eye view, and a blink (3–5 frames) is too
//     brief for the views learned during the call. The observer (dlib's 68
//     points, the one that teaches the calibration) reads each eye's aspect
//     ratio, and EyeAperture turns it into that eye's lid for this person
//     (its blink point following the person's usual aperture through the
//     call: UsualAperture).
//   - The jaw, given the person's closed-mouth reading (MouthAperture):
//     the views' read-out of the mouth window followed it at r 0.80 on
//     franck, 0.71 on a darkened copy; the observer's mouth opening is the
//     landmarks' own.
//   - The brows' height, given the person's usual brow height (BrowLevel):
//     each side's frontalis move together to the observer's level, the
//     views keeping which of inner and outer rises more (the views' brows
//     read 0.07 against the observer on a darkened franck).
//   - The taught controls (taught_controls.h: head yaw, pitch, the smile)
//     and the head's roll from the landmark teacher's fit of this frame
//     (run on the observer's thread: FrameObserver's fitter), when one is
//     given and trusted. The tracker's roll comes from its lattice of
//     rotated views; the fit's is the eye line itself.
//   - The smile's level, given the person's mouth width at rest
//     (SmileWidth): both zygomatics moved together to the observer's
//     width, the fit (or the views) keeping which side smiles more; the
//     fit's zygomatics followed the width at r 0.74–0.77 on cap12 and
//     cap13.
//
// Timing: the frame goes to the observer's own thread when it arrives
// (OnFrame), so the detector runs beside the tracker; OnMapped waits for
// this frame's reading up to `wait` (the loop is idle until the next frame
// anyway), and that wait is reported apart from analysis time. When the
// reading is late, the lids are the views' read-out now plus the
// observer's correction on the last observed frame (at most kMaxAgeFrames
// old),
//
//   lid_t = views_t + (observed_k − views_k),
//
// and the taught controls that frame's fit; with no recent reading (no face
// found, the worker behind), the views' (and the online learner's) values
// stand.
//
// Thread-safety: as FrameStage.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>

#include "sender/observe/brow_level.h"
#include "sender/observe/eye_aperture.h"
#include "sender/observe/frame_observer.h"
#include "sender/observe/mouth_aperture.h"
#include "sender/observe/smile_width.h"
#include "sender/observe/usual_aperture.h"
#include "sender/pipeline/frame_stage.h"

namespace mimic {

struct ObservedFaceStats {
  int64_t on_time = 0;     // frames set from their own reading
  int64_t late = 0;        // frames set from an earlier frame's
  int64_t views_only = 0;  // frames left to the views
  int64_t fitted = 0;      // frames whose taught controls came from a fit
};

class ObservedFaceStage final : public FrameStage {
 public:
  static constexpr int64_t kMaxAgeFrames = 3;
  // The observer follows the face by its points and scans for it every
  // this many frames (landmark_detector.h): a reading then costs the
  // shape predictor, mostly, and arrives on time on a loaded machine.
  static constexpr int kRedetectEvery = 5;

  // `observer` with a fitter sets the taught controls as well as the lids;
  // a valid `mouth` sets the jaw too, a valid `brows` the frontalis, a
  // valid `smile` the zygomatics' level.
  ObservedFaceStage(std::unique_ptr<FrameObserver> observer, EyeAperture aperture,
                    MouthAperture mouth, BrowLevel brows, SmileWidth smile,
                    std::chrono::microseconds wait);

  void OnFrame(const Frame& frame) override;
  void OnMapped(const Frame& frame, const PerceptualState& state, MotorVector* y) override;
  Micros TakeWaitMicros() override;

  ObservedFaceStats stats() const { return stats_; }
  // The lid scale now (the calibration's, its median followed through the call).
  const EyeAperture& aperture() const { return usual_.aperture(); }
  FrameObserverStats observer_stats() const { return observer_->stats(); }
  // The closing log line: frames on time, late, left to the views.
  void LogSummary() const;

 private:
  struct ViewsSample {
    int64_t index = -1;
    float left = 0, right = 0, jaw = 0;
    float brow_left = 0, brow_right = 0;  // mean of each side's frontalis
  };
  std::unique_ptr<FrameObserver> observer_;
  UsualAperture usual_;
  MouthAperture mouth_;
  BrowLevel brows_;
  SmileWidth smile_;
  int64_t last_counted_ = -1;  // the newest reading counted in usual_
  std::chrono::microseconds wait_;
  std::array<ViewsSample, 8> history_{};  // the views' lids, jaw and brows of recent frames
  Micros waited_us_ = 0;
  ObservedFaceStats stats_;
};

}  // namespace mimic
