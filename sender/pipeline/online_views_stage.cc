#include "sender/pipeline/online_views_stage.h"

#include "common/base/log.h"
#include "sender/pipeline/sender_pipeline.h"
#include "sender/profile/profile_tracker.h"

namespace mimic {

void OnlineViewsStage::OnMapped(const Frame& frame, const PerceptualState& state,
                                MotorVector* y) {
  (void)state;
  const std::optional<TaughtFit> fit = learner_->LatestFit();
  if (!fit || frame.index - fit->frame_index > kMaxFitAgeFrames ||
      frame.index < fit->frame_index) {
    return;
  }
  for (const int c : kTaughtControls) (*y)[c] = fit->y[c];
}

Status OnlineViewsStage::Finish(const SenderPipeline& pipeline, profile::Profile profile,
                                const std::string& path) const {
  const OnlineLearnerStats s = learner_->stats();
  std::string added;
  int total = 0;
  for (int r = 0; r < kNumFaceRegions; ++r) {
    if (s.views_added[r] == 0) continue;
    total += s.views_added[r];
    added += std::string(added.empty() ? " (" : ", ") + FaceRegionName(static_cast<FaceRegion>(r)) +
             " " + std::to_string(s.views_added[r]);
  }
  if (!added.empty()) added += ")";
  MIMIC_LOG_INFO("online views: %d learned%s; %lld frames labelled, %lld unusable, %lld skipped "
                 "while busy; %lld read-out refits",
                 total, added.c_str(), static_cast<long long>(s.labelled),
                 static_cast<long long>(s.untrusted), static_cast<long long>(s.dropped_busy),
                 static_cast<long long>(s.refits));
  if (path.empty() || s.updates_applied == 0) return Status::Ok();
  AppendLearnedViews(pipeline.tracker(), &profile);
  StoreMapper(pipeline.mapper(), &profile);
  MIMIC_RETURN_IF_ERROR(SaveProfile(profile, path));
  MIMIC_LOG_INFO("wrote profile %s with the views learned during the call", path.c_str());
  return Status::Ok();
}

OnlineViewsStage* AddOnlineViews(SenderPipeline& pipeline, std::unique_ptr<OnlineLearner> learner) {
  if (!learner) return nullptr;
  auto stage = std::make_unique<OnlineViewsStage>(std::move(learner));
  OnlineViewsStage* raw = stage.get();
  pipeline.AddStage(std::move(stage));
  return raw;
}

}  // namespace mimic
