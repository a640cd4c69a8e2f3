// mimic-calibrate: makes a calibration profile from a recording (paper §5,
// model-driven): frames are tracked with view clustering, the frames
// inside each labelled segment are paired with that segment's target
// expression, the RBF interpolators are fitted and the profile is written
// atomically. `--synthetic` records the same from the still-photo
// synthetic actor performing a scripted session instead of a video
// (sender/setup/synthetic_calibration.h).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "common/base/flags.h"
#include "common/base/progress.h"
#include "sender/calib/calibrator.h"
#include "sender/calib/targets.h"
#include "sender/capture/source.h"
#include "sender/profile/profile_io.h"
#include "sender/setup/synthetic_calibration.h"

int main(int argc, char** argv) {
  std::string video, out, roi, coupling = "decoupled", kernel = "linear", user;
  std::string still = "/usr/share/doc/facedetect/examples/grace_hopper_512x512.jpg";
  std::vector<std::string> segments, expressions;
  bool synthetic = false, user_driven = false;
  double theta = 0.7, width = 1.0;
  mimic::Flags flags(
      "mimic-calibrate",
      "--out PROFILE (--video FILE (--segment A-Bs=LABEL ... | --user-driven) | --synthetic)",
      "Calibrates Mimic's perception-to-action mapping (paper section 5) and writes a\n"
      "profile. Model-driven from a recording: each --segment says which target\n"
      "expression the user was mimicking between two times; frames are tracked with\n"
      "view clustering, paired with the targets, and RBF interpolators fitted.\n"
      "Built-in targets: neutral, smile, surprise, frown, jaw_open, blink, blink_l,\n"
      "blink_r, pucker; others with --expression NAME=control:value,...\n"
      "User-driven (--user-driven): no labels; the clip starts neutral, and each view's\n"
      "target is fitted from the optical flow against the face model's muscles.\n"
      "--synthetic calibrates on the still-photo synthetic actor instead.");
  flags.AddString("video", &video, "recording to calibrate from (any FFmpeg-readable file)",
                  "FILE");
  flags.AddList("segment", &segments, "labelled time range, e.g. 0-2s=neutral (repeatable)",
                "A-Bs=LABEL");
  flags.AddList("expression", &expressions, "define a target: NAME=control:value,...", "SPEC");
  flags.AddBool("synthetic", &synthetic, "calibrate on the synthetic still-photo actor");
  flags.AddString("still", &still, "photo for --synthetic", "FILE");
  flags.AddBool("user-driven", &user_driven,
                "derive each view's target from optical flow (no --segment)");
  flags.AddString("out", &out, "profile to write (atomically)", "PROFILE");
  flags.AddString("roi", &roi, "initial face window X,Y,W,H (default: Haar cascade)", "X,Y,W,H");
  flags.AddString("coupling", &coupling, "decoupled (per region) or full_face", "MODE");
  flags.AddString("kernel", &kernel, "RBF kernel: linear, gaussian, multiquadric, thin_plate",
                  "NAME");
  flags.AddDouble("kernel-width", &width, "width for gaussian and multiquadric kernels");
  flags.AddDouble("theta", &theta, "view clustering threshold (paper: 0.7)");
  flags.AddString("user", &user, "user name stored in the profile", "NAME");
  return mimic::RunMain(flags, argc, argv, [&]() -> mimic::StatusOr<int> {
    using namespace mimic;
    if (out.empty()) return InvalidArgument("--out PROFILE is required");
    if (user_driven && (synthetic || !segments.empty())) {
      return InvalidArgument("--user-driven takes --video FILE and no --segment or --synthetic");
    }
    if (synthetic == !video.empty())
      return InvalidArgument("give exactly one of --video and --synthetic");
    CalibratorOptions options;
    options.user_name = user;
    options.created_by = "mimic-calibrate 0.1";
    options.tracker.theta = static_cast<float>(theta);
    if (coupling == "full_face") {
      options.coupling = Coupling::kFullFace;
    } else if (coupling != "decoupled") {
      return InvalidArgument("--coupling must be decoupled or full_face");
    }
    MIMIC_ASSIGN_OR_RETURN(options.rbf.kernel, ParseRbfKernel(kernel));
    options.rbf.width = static_cast<float>(width);
    if (!roi.empty()) {
      MIMIC_ASSIGN_OR_RETURN(cv::Rect r, ParseRoi(roi));
      options.tracker.roi = r;
    }

    std::unique_ptr<Source> source;
    std::vector<CalibrationTarget> targets;
    std::function<int(double)> label_at;
    SyntheticCalibration synthetic_run;
    if (synthetic) {
      MIMIC_ASSIGN_OR_RETURN(synthetic_run, OpenSyntheticCalibration(still));
      source = std::move(synthetic_run.source);
      targets = synthetic_run.targets;
      label_at = [&synthetic_run](double t) { return synthetic_run.LabelAt(t); };
    } else {
      std::vector<CalibrationTarget> defined;
      for (const auto& e : expressions) {
        MIMIC_ASSIGN_OR_RETURN(CalibrationTarget t, ParseTarget(e));
        defined.push_back(t);
      }
      if (!user_driven && segments.empty()) {
        return InvalidArgument("no segments given (--segment A-Bs=LABEL, or --user-driven)");
      }
      MIMIC_ASSIGN_OR_RETURN(ResolvedSegments resolved, ResolveSegments(segments, defined));
      targets = resolved.targets;
      MIMIC_ASSIGN_OR_RETURN(source, OpenSource(video));
      label_at = [resolved](double t) { return resolved.TargetAt(t); };
    }

    MIMIC_ASSIGN_OR_RETURN(std::unique_ptr<Calibrator> calibrator, Calibrator::Create(options));
    const int64_t total = source->info().frame_count > 0 ? source->info().frame_count : 0;
    {
      ProgressBar bar("track", total);
      int64_t n = 0;
      while (!source->AtEnd()) {
        MIMIC_ASSIGN_OR_RETURN(Frame frame, source->Next());
        MIMIC_RETURN_IF_ERROR(
            user_driven ? calibrator->AddFrame(frame, -1, true)
                        : calibrator->AddFrame(frame, label_at(frame.capture_time * 1e-6)));
        bar.Update(++n);
      }
      bar.Done();
    }
    std::unique_ptr<ProgressBar> fit_bar;
    const ProgressFn progress = [&](int64_t done, int64_t all) {
      if (!fit_bar) fit_bar = std::make_unique<ProgressBar>("fit", all);
      fit_bar->Update(done);
    };
    // The flags were checked above: a fit that fails now failed on the video.
    StatusOr<CalibrationResult> fitted = user_driven
                                             ? calibrator->FinishUserDriven(progress)
                                             : calibrator->FinishModelDriven(targets, progress);
    if (!fitted.ok()) return AsInputFailure(fitted.status());
    CalibrationResult result = std::move(*fitted);
    if (fit_bar) fit_bar->Done();
    MIMIC_RETURN_IF_ERROR(SaveProfile(result.profile, out));
    std::printf(
        "%s: %lld frames (%lld without a face), %zu labelled; views: face %d, eyes %d/%d, "
        "brows %d/%d, mouth %d; %d targets; %s coupling\n",
        out.c_str(), static_cast<long long>(calibrator->frames_seen()),
        static_cast<long long>(calibrator->frames_lost()), calibrator->kept().size(),
        result.views[0], result.views[1], result.views[2], result.views[3], result.views[4],
        result.views[5], static_cast<int>(targets.size()), CouplingName(options.coupling));
    return kExitOk;
  });
}
