// OnlineViewsStage: views learned during the call (sender/learn/
// online_learner.h) as a pipeline stage — every tracked frame is offered to
// the learner's worker (OnTracked), what it learned is swapped in at the
// frame boundary (AfterFrame), and the head's yaw and pitch are the
// teacher's latest (OnMapped; OnlineLearner::LatestPose) while it is at
// most kMaxPoseAgeFrames old. A separate target
// (mimic_online_views_stage) so the pipeline itself links no landmark
// observer.
//
// Thread-safety: as FrameStage; the learner's worker is its own.
#pragma once

#include <memory>
#include <string>
#include <utility>

#include "common/base/status.h"
#include "sender/learn/online_learner.h"
#include "sender/pipeline/frame_stage.h"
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

  // Half a second at 24 fps: older, the face region's read-out stands.
  static constexpr int64_t kMaxPoseAgeFrames = 12;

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
