#include "sender/apps/sender_setup.h"

#include <cstdio>

#include "common/base/log.h"
#include "common/base/progress.h"
#include "sender/calib/calibrator.h"
#include "sender/calib/session.h"
#include "sender/calib/targets.h"
#include "sender/profile/profile_io.h"
#include "sender/profile/profile_tracker.h"

namespace mimic {
namespace {

bool IsLive(const std::string& spec) {
  return spec.rfind("camera:", 0) == 0 || spec.rfind("/dev/video", 0) == 0;
}

}  // namespace

void AddSetupFlags(Flags& flags, SetupOptions* o) {
  flags.AddString("input", &o->input,
                  "camera:N, /dev/videoN, a video file, or a folder/glob of images", "SPEC");
  flags.AddString("profile", &o->profile, "use a saved calibration profile", "FILE");
  flags.AddString("save-profile", &o->save_profile, "write the calibration to this profile",
                  "FILE");
  flags.AddDouble("calibrate-seconds", &o->calibrate_seconds,
                  "without --profile: seconds of input to calibrate on", "S");
  flags.AddList("segment", &o->segments,
                "model-driven calibration: the user mimics LABEL between A and B seconds",
                "A-Bs=LABEL");
  flags.AddString("roi", &o->roi, "initial face window instead of the face cascade", "X,Y,W,H");
  flags.AddString("coupling", &o->coupling, "decoupled (per region) or full_face", "MODE");
  flags.AddDouble("theta", &o->theta, "view clustering threshold (paper: 0.7)");
}

StatusOr<SenderSetup> PrepareSender(const SetupOptions& o) {
  if (o.input.empty()) return InvalidArgument("--input is required");
  SenderSetup setup;
  MIMIC_ASSIGN_OR_RETURN(setup.source, OpenSource(o.input));
  MIMIC_LOG_INFO("input: %s (%dx%d, %.3g fps)", setup.source->info().description.c_str(),
                 setup.source->info().width, setup.source->info().height,
                 setup.source->info().fps);

  CalibratorOptions options;
  options.created_by = "mimic-send";
  options.tracker.theta = static_cast<float>(o.theta);
  if (o.coupling == "full_face") {
    options.coupling = Coupling::kFullFace;
  } else if (o.coupling != "decoupled") {
    return InvalidArgument("--coupling must be decoupled or full_face");
  }
  if (!o.roi.empty()) {
    MIMIC_ASSIGN_OR_RETURN(cv::Rect r, ParseRoi(o.roi));
    options.tracker.roi = r;
  }

  if (!o.profile.empty()) {
    MIMIC_ASSIGN_OR_RETURN(setup.profile, LoadProfile(o.profile));
    MIMIC_ASSIGN_OR_RETURN(setup.mapper, MapperFromProfile(setup.profile));
    StatusOr<std::unique_ptr<Tracker>> tracker = TrackerFromProfile(setup.profile, options.tracker);
    if (!tracker.ok()) return tracker.status().WithContext(o.profile);
    setup.tracker = std::move(*tracker);
    std::string views;
    for (int r = 0; r < setup.tracker->num_regions(); ++r) {
      views += std::string(r ? ", " : "") + FaceRegionName(static_cast<FaceRegion>(r)) + " " +
               std::to_string(setup.tracker->network(static_cast<FaceRegion>(r)).num_views());
    }
    MIMIC_LOG_INFO("profile %s: %s coupling, face width %.0f px, views per region: %s",
                   o.profile.c_str(), CouplingName(setup.mapper.coupling()),
                   setup.profile.face_width_px(), views.c_str());
    if (!o.save_profile.empty()) {
      MIMIC_RETURN_IF_ERROR(SaveProfile(setup.profile, o.save_profile));
      MIMIC_LOG_INFO("wrote profile %s", o.save_profile.c_str());
    }
    return setup;
  }

  if (!(o.calibrate_seconds > 0 && o.calibrate_seconds <= 600)) {
    return InvalidArgument("--calibrate-seconds must be in (0, 600]");
  }
  // Model-driven labels, if any; none: user-driven.
  MIMIC_ASSIGN_OR_RETURN(const ResolvedSegments resolved, ResolveSegments(o.segments));
  const std::vector<LabelledSegment>& segments = resolved.segments;
  const std::vector<CalibrationTarget>& targets = resolved.targets;
  const bool model_driven = !segments.empty();
  const double span = model_driven ? std::max(o.calibrate_seconds, segments.back().end_s)
                                   : o.calibrate_seconds;

  MIMIC_ASSIGN_OR_RETURN(std::unique_ptr<Calibrator> calibrator, Calibrator::Create(options));
  const bool live = IsLive(o.input);
  const double fps = setup.source->info().fps > 0 ? setup.source->info().fps : 30.0;
  const int64_t frames_wanted = static_cast<int64_t>(span * fps);
  {
    ProgressBar bar(model_driven ? "calibrate (model-driven)" : "calibrate (user-driven)",
                    frames_wanted);
    Micros t0 = -1;
    for (int64_t n = 0; n < frames_wanted && !setup.source->AtEnd(); ++n) {
      MIMIC_ASSIGN_OR_RETURN(Frame frame, setup.source->Next());
      if (t0 < 0) t0 = frame.capture_time;
      const double t = (frame.capture_time - t0) * 1e-6;
      int label = -1;
      if (model_driven) label = resolved.TargetAt(t);
      MIMIC_RETURN_IF_ERROR(model_driven ? calibrator->AddFrame(frame, label)
                                         : calibrator->AddFrame(frame, -1, true));
      bar.Update(n + 1);
    }
    bar.Done();
  }
  MIMIC_LOG_INFO("calibration: %lld frames tracked, face lost in %lld",
                 static_cast<long long>(calibrator->frames_seen()),
                 static_cast<long long>(calibrator->frames_lost()));
  ProgressBar fit("fit", 1);
  auto progress = [&fit](int64_t done, int64_t total) {
    (void)total;
    fit.Update(done);
  };
  StatusOr<CalibrationResult> result = model_driven
                                            ? calibrator->FinishModelDriven(targets, progress)
                                            : calibrator->FinishUserDriven(progress);
  fit.Done();
  if (!result.ok()) return result.status().WithContext("calibration failed");
  setup.mapper = std::move(result->mapper);
  setup.profile = std::move(result->profile);
  std::string views;
  for (int r = 0; r < kNumFaceRegions; ++r) {
    views += std::string(r ? ", " : "") + FaceRegionName(static_cast<FaceRegion>(r)) + " " +
             std::to_string(result->views[r]);
  }
  MIMIC_LOG_INFO("calibrated (%s): views per region: %s",
                 model_driven ? "model-driven" : "user-driven", views.c_str());
  if (!o.save_profile.empty()) {
    MIMIC_RETURN_IF_ERROR(SaveProfile(setup.profile, o.save_profile));
    MIMIC_LOG_INFO("wrote profile %s", o.save_profile.c_str());
  }
  setup.tracker = calibrator->ReleaseTracker();
  setup.tracker->set_learning(false);
  if (!live) {
    MIMIC_ASSIGN_OR_RETURN(setup.source, OpenSource(o.input));
  }
  return setup;
}

}  // namespace mimic
