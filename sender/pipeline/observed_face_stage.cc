#include "sender/pipeline/observed_face_stage.h"

#include <algorithm>
#include <utility>

#include "common/base/log.h"
#include "sender/observe/observation.h"
#include "sender/pipeline/taught_controls.h"

namespace mimic {

ObservedFaceStage::ObservedFaceStage(std::unique_ptr<FrameObserver> observer, EyeAperture aperture,
                                     MouthAperture mouth, BrowLevel brows, SmileWidth smile,
                                     std::chrono::microseconds wait)
    : observer_(std::move(observer)),
      usual_(aperture),
      mouth_(mouth),
      brows_(brows),
      smile_(smile),
      wait_(wait) {}

namespace {

float BrowMean(const MotorVector& y, int inner, int outer) { return 0.5f * (y[inner] + y[outer]); }

// Moves a side's two frontalis by `shift` each: their mean goes where the
// observer says, the views' difference between them stays.
void SetBrow(MotorVector* y, int inner, int outer, float shift) {
  (*y)[inner] = std::clamp((*y)[inner] + shift, 0.0f, 1.0f);
  (*y)[outer] = std::clamp((*y)[outer] + shift, 0.0f, 1.0f);
}

// Moves both zygomatics so their mean is `level`; which side smiles more
// (the fit's or the views') stays.
void SetSmile(MotorVector* y, float level) {
  const float shift = level - 0.5f * ((*y)[kZygomaticMajorL] + (*y)[kZygomaticMajorR]);
  (*y)[kZygomaticMajorL] = std::clamp((*y)[kZygomaticMajorL] + shift, 0.0f, 1.0f);
  (*y)[kZygomaticMajorR] = std::clamp((*y)[kZygomaticMajorR] + shift, 0.0f, 1.0f);
}

}  // namespace

void ObservedFaceStage::OnFrame(const Frame& frame) { observer_->Submit(frame.index, frame.grey); }

void ObservedFaceStage::OnMapped(const Frame& frame, const PerceptualState& state, MotorVector* y) {
  (void)state;
  ViewsSample& now = history_[static_cast<size_t>(frame.index) % history_.size()];
  now = {frame.index,
         (*y)[kUpperEyelidL],
         (*y)[kUpperEyelidR],
         (*y)[kJawOpen],
         BrowMean(*y, kFrontalisInnerL, kFrontalisOuterL),
         BrowMean(*y, kFrontalisInnerR, kFrontalisOuterR)};

  const auto t0 = std::chrono::steady_clock::now();
  std::optional<ObservedFrame> seen = observer_->Await(frame.index, wait_);
  waited_us_ +=
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - t0)
          .count();
  if (!seen) seen = observer_->Latest();
  if (!seen || !seen->landmarks || frame.index - seen->index > kMaxAgeFrames ||
      seen->index > frame.index) {
    ++stats_.views_only;
    return;
  }
  if (seen->fit) {
    for (const int c : kTaughtControls) (*y)[c] = seen->fit->y[c];
    // A fit of this frame also has the roll right (the eye line), which
    // the learner's fits, a few frames old, would put late.
    (*y)[kHeadRoll] = seen->fit->y[kHeadRoll];
    ++stats_.fitted;
  }
  const ObserverSignals s = Measure(*seen->landmarks);
  // The far face narrows a pitched head's eye itself (eye_aperture.h).
  const float far_narrowing = FarEyeAspectAtPitch((*y)[kHeadPitch]);
  const float ear_l = s.ear_l / far_narrowing, ear_r = s.ear_r / far_narrowing;
  if (seen->index > last_counted_) {
    usual_.Add(ear_l, ear_r);
    last_counted_ = seen->index;
  }
  const EyeAperture& aperture = usual_.aperture();
  const float left = aperture.LidLeft(ear_l), right = aperture.LidRight(ear_r);
  const float jaw = mouth_.Jaw(s.mouth_open);
  const float brow_left = brows_.Left(s.brow_l), brow_right = brows_.Right(s.brow_r);
  // Like the fit's taught controls, the smile is the reading's frame's.
  if (smile_.valid()) SetSmile(y, smile_.Level(s.mouth_width));
  // The reading is this frame's or an earlier one's: each value is the
  // observer's plus what the views moved since that frame (nothing, on time).
  const bool on_time = seen->index == frame.index;
  const ViewsSample& then =
      on_time ? now : history_[static_cast<size_t>(seen->index) % history_.size()];
  if (then.index != seen->index) {
    ++stats_.views_only;  // that frame had no mapped face
    return;
  }
  (*y)[kUpperEyelidL] = std::clamp(left + (now.left - then.left), 0.0f, 1.0f);
  (*y)[kUpperEyelidR] = std::clamp(right + (now.right - then.right), 0.0f, 1.0f);
  if (mouth_.valid()) (*y)[kJawOpen] = std::clamp(jaw + (now.jaw - then.jaw), 0.0f, 1.0f);
  if (brows_.valid()) {
    SetBrow(y, kFrontalisInnerL, kFrontalisOuterL, brow_left - then.brow_left);
    SetBrow(y, kFrontalisInnerR, kFrontalisOuterR, brow_right - then.brow_right);
  }
  ++(on_time ? stats_.on_time : stats_.late);
}

Micros ObservedFaceStage::TakeWaitMicros() { return std::exchange(waited_us_, 0); }

void ObservedFaceStage::LogSummary() const {
  const FrameObserverStats o = observer_->stats();
  MIMIC_LOG_INFO(
      "observed face: %lld frames from their own landmarks, %lld from an earlier frame's, %lld "
      "from the views alone, %lld with the teacher's fit; the observer found the face in %lld of "
      "%lld frames (%lld skipped while busy), %.1f ms a frame detecting, %.1f fitting",
      static_cast<long long>(stats_.on_time), static_cast<long long>(stats_.late),
      static_cast<long long>(stats_.views_only), static_cast<long long>(stats_.fitted),
      static_cast<long long>(o.found), static_cast<long long>(o.observed),
      static_cast<long long>(o.skipped), o.observed ? o.detect_us / 1000.0 / o.observed : 0.0,
      o.observed ? o.fit_us / 1000.0 / o.observed : 0.0);
  if (brows_.valid()) {
    MIMIC_LOG_INFO("observed face: the brows' frontalis from their height over %.3f / %.3f IOD "
                   "(left / right at rest)",
                   brows_.rest_left(), brows_.rest_right());
  }
  if (smile_.valid()) {
    MIMIC_LOG_INFO("observed face: the smile from the mouth's width over %.3f IOD (at rest)",
                   smile_.rest());
  }
  if (mouth_.valid()) {
    MIMIC_LOG_INFO("observed face: the jaw from the mouth's opening over %.3f (lips together)",
                   mouth_.closed());
  }
  const EyeAperture& a = usual_.aperture();
  if (a.valid()) {
    MIMIC_LOG_INFO(
        "observed face: blink point (aspect ratio at half-shut lids) left %.3f, right %.3f",
        a.left().half, a.right().half);
  }
}

}  // namespace mimic
