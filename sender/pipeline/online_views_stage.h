// OnlineViewsStage: views learned during the call (sender/learn/
// online_learner.h) as a pipeline stage — every tracked frame is offered to
// the learner's worker (OnTracked), what it learned is swapped in at the
// frame boundary (AfterFrame), and the controls in kTaughtControls are the
// teacher's latest fit (OnMapped; OnlineLearner::LatestFit) while it is at
// most kMaxFitAgeFrames old. Those are slow controls the views do not
// separate, measured on the real clips against the observer (sender side,
// docs/perception.md): head yaw and pitch (the full face's read-out barely
// moves: cap12 streamed yaw at 0.004 rad standard deviation, the teacher's
// fits 0.08) and the smile (cap13's mouth views read it at -0.2).
// Fast ones stay on the views: fits come every 2nd-4th frame, a frame or
// two late, and held that way they lose blinks and syllables.
//
// Thread-safety: as FrameStage; the learner's worker is its own.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <utility>

#include "common/base/status.h"
#include "sender/learn/online_learner.h"
#include "sender/pipeline/frame_stage.h"
#include "sender/pipeline/taught_controls.h"
#include "sender/profile/profile_io.h"

namespace mimic {

class SenderPipeline;

class OnlineViewsStage final : public FrameStage {
 public:
  explicit OnlineViewsStage(std::unique_ptr<OnlineLearner> learner)
      : learner_(std::move(learner)) {}

  Status OnTracked(const Frame& frame, const PerceptualState& state, Tracker& tracker) override {
    learner_->Offer(frame, state, tracker);
    return Status::Ok();
  }
  void OnMapped(const Frame& frame, const PerceptualState& state, MotorVector* y) override;
  void AfterFrame(Tracker& tracker, Mapper& mapper) override { learner_->Apply(&tracker, &mapper); }

  // Half a second at 24 fps: older, the views' read-out stands.
  static constexpr int64_t kMaxFitAgeFrames = 12;

  const OnlineLearner& learner() const { return *learner_; }

  // After the stream: logs what was learned and, when anything was and
  // `path` is not empty, writes `profile` with the learned views and
  // read-outs added (atomically).
  Status Finish(const SenderPipeline& pipeline, profile::Profile profile,
                const std::string& path) const;

 private:
  std::unique_ptr<OnlineLearner> learner_;
};

// Adds an OnlineViewsStage over `learner` to `pipeline` and returns it
// (owned by the pipeline); nullptr, adding nothing, when `learner` is null.
OnlineViewsStage* AddOnlineViews(SenderPipeline& pipeline, std::unique_ptr<OnlineLearner> learner);

}  // namespace mimic
