#include "sender/setup/synthetic_calibration.h"

#include "sender/capture/still_actor_source.h"

namespace mimic {
namespace {

// The synthetic session: neutral, smile, surprise at half and full, on
// the still actor (which renders exactly these two expressions).
struct SyntheticPlan {
  std::vector<CalibrationTarget> targets;
  std::vector<float> smile, surprise;
};

SyntheticPlan MakeSyntheticPlan() {
  SyntheticPlan p;
  const struct {
    const char* name;
    float smile, surprise;
  } kSteps[] = {{"neutral", 0, 0},          {"smile_half", 0.5f, 0}, {"smile", 1, 0},
                {"surprise_half", 0, 0.5f}, {"surprise", 0, 1},      {"neutral_again", 0, 0}};
  for (const auto& s : kSteps) {
    MotorVector y = NeutralMotorVector();
    y[kZygomaticMajorL] = y[kZygomaticMajorR] = s.smile;
    y[kFrontalisInnerL] = y[kFrontalisInnerR] = s.surprise;
    p.targets.push_back({s.name, y});
    p.smile.push_back(s.smile);
    p.surprise.push_back(s.surprise);
  }
  return p;
}

}  // namespace

StatusOr<SyntheticCalibration> OpenSyntheticCalibration(const std::string& still) {
  const SyntheticPlan plan = MakeSyntheticPlan();
  SessionOptions so;
  so.countdown_s = 0.5;
  so.hold_s = 1.0;
  so.settle_s = 0.2;
  MIMIC_ASSIGN_OR_RETURN(ModelDrivenSession s, ModelDrivenSession::Create(plan.targets, so));
  SyntheticCalibration c;
  c.session = std::make_unique<ModelDrivenSession>(std::move(s));
  StillActorOptions ao;
  ao.image_path = still;
  ao.frame_count = static_cast<int64_t>(c.session->duration_s() * ao.fps);
  const ModelDrivenSession* sp = c.session.get();
  ao.script = [sp, plan, fps = ao.fps](int64_t i) {
    ActorState st;
    st.pose.tx = 159;
    st.pose.ty = 119;
    st.noise_sigma = 4;
    const auto step = sp->At(i / fps);
    const int k = step.target < 0 ? static_cast<int>(plan.targets.size()) - 1 : step.target;
    const int from = k > 0 ? k - 1 : 0;
    float a = 1;
    if (step.phase == ModelDrivenSession::Phase::kCountdown) {
      a = static_cast<float>(1 - step.remaining_s / sp->options().countdown_s);
    }
    st.smile = plan.smile[from] + a * (plan.smile[k] - plan.smile[from]);
    st.surprise = plan.surprise[from] + a * (plan.surprise[k] - plan.surprise[from]);
    return st;
  };
  MIMIC_ASSIGN_OR_RETURN(auto actor, StillActorSource::Open(std::move(ao)));
  c.source = std::move(actor);
  c.targets = plan.targets;
  return c;
}

}  // namespace mimic
