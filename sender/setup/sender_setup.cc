#include "sender/setup/sender_setup.h"

#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "common/appearance/appearance.h"
#include "common/base/log.h"
#include "common/base/progress.h"
#include "common/face/face_model.h"
#include "sender/appearance/appearance_capture.h"
#include "sender/calib/calibrator.h"
#include "sender/calib/session.h"
#include "sender/calib/targets.h"
#include "sender/calib/user_driven.h"
#include "sender/calib/face_crop.h"
#include "sender/learn/online_learner.h"
#include "sender/observe/frame_observer.h"
#include "sender/observe/landmark_detector.h"
#include "sender/observe/observation.h"
#include "sender/pipeline/lid_coupling_stage.h"
#include "sender/pipeline/observed_face_stage.h"
#include "sender/pipeline/online_views_stage.h"
#include "sender/pipeline/sender_pipeline.h"
#include "sender/pipeline/teacher_blend_stage.h"
#include "sender/profile/profile_io.h"
#include "sender/profile/profile_tracker.h"
#include "sender/setup/live_calibration.h"

namespace mimic {
namespace {

EyeRange FromProto(const profile::EyeRange& e) { return EyeRange{e.open(), e.half(), e.shut()}; }

void ToProto(const EyeRange& r, profile::EyeRange* e) {
  e->set_open(r.open);
  e->set_half(r.half);
  e->set_shut(r.shut);
}

void ToProto(const TeacherIdentity& t, profile::TeacherIdentity* out) {
  out->Clear();
  for (int k = 0; k < kNumModelLandmarks; ++k) {
    for (int d = 0; d < 3; ++d) out->add_delta_mm(static_cast<float>(t.delta(d, k)));
  }
  out->set_usual_yaw(static_cast<float>(t.usual_yaw));
  out->set_usual_pitch(static_cast<float>(t.usual_pitch));
  for (const double f : t.field_scale) out->add_field_scale(static_cast<float>(f));
}

// The profile's teacher: the face model's landmark basis with the person's
// identity (profile_io checked the sizes).
StatusOr<LandmarkTeacher> TeacherFromProfile(const profile::TeacherIdentity& in) {
  TeacherIdentity t;
  for (int k = 0; k < kNumModelLandmarks; ++k) {
    for (int d = 0; d < 3; ++d) t.delta(d, k) = in.delta_mm(3 * k + d);
  }
  t.usual_yaw = in.usual_yaw();
  t.usual_pitch = in.usual_pitch();
  for (int j = 0; j < kNumMuscles; ++j) t.field_scale[j] = in.field_scale(j);
  const FaceModel model;
  LandmarkTeacher teacher(MakeLandmarkBasis(MuscleFieldsFromModel(model)));
  MIMIC_RETURN_IF_ERROR(teacher.SetPerson(t));
  return teacher;
}

void LogEyeOpenings(const EyeAperture& a, const char* from) {
  MIMIC_LOG_INFO("%s: eye openings (open, half, shut) left %.3f %.3f %.3f, right %.3f %.3f %.3f",
                 from, a.left().open, a.left().half, a.left().shut, a.right().open, a.right().half,
                 a.right().shut);
}

bool IsLive(const std::string& spec) {
  return spec.rfind("camera:", 0) == 0 || spec.rfind("/dev/video", 0) == 0;
}

// Label-free calibration counts its seconds over frames with a usable face
// (Calibrator::AddFrame keeps them), not over the input: a clip that opens
// without a face, or a face that leaves for a while, still gets the
// seconds asked for. It waits at most this long (input seconds; or
// kWaitFactor × the seconds asked for, if longer) ...
constexpr double kWaitLimitS = 60.0;
constexpr double kWaitFactor = 5.0;
// ... and settles, when the input ends or that limit passes first, for this
// many face seconds (or all that were asked for, if fewer); under that it
// gives up.
constexpr double kMinFaceS = 2.0;

// Records a user-driven calibration: frames until `seconds` of them had a
// usable face, the input ended or the wait limit passed.
// kUnusableInput when too few frames had a face.
// `observer` (may be null: the flow teacher) reads every kept frame's
// landmarks for the landmark teacher.
// `capture` (may be null) is offered every kept frame with landmarks and
// colour, for the person's appearance.
Status RecordUserDriven(Source& source, double seconds, double fps, LandmarkDetector* observer,
                        Calibrator* calibrator, const CalibrationFrameHandler& on_frame,
                        AppearanceCapture* capture) {
  const auto frames_for = [fps](double s) {
    return std::max<int64_t>(1, static_cast<int64_t>(std::lround(s * fps)));
  };
  const int64_t needed = frames_for(seconds);
  const int64_t minimum = std::min(needed, frames_for(kMinFaceS));
  const int64_t limit = frames_for(std::max(kWaitLimitS, kWaitFactor * seconds));
  // The note changes only after this many frames in a row without a usable
  // face (the tracker's own hysteresis is 5 frames), so a log is not
  // flooded by a face that flickers.
  const int64_t note_after = std::max<int64_t>(5, frames_for(0.5));
  const auto kept = [&] { return static_cast<int64_t>(calibrator->kept().size()); };
  ProgressBar bar(observer ? "calibrate (landmark-taught): frames with a face"
                           : "calibrate (user-driven): frames with a face",
                  needed);
  std::string note = "waiting for a face…";
  bar.SetNote(note);
  int64_t n = 0, dropped_in_row = 0;
  for (; kept() < needed && n < limit && !source.AtEnd(); ++n) {
    MIMIC_ASSIGN_OR_RETURN(Frame frame, source.Next());
    const cv::Mat colour = frame.colour;  // the handler's; calibration keeps none of it
    frame.colour.release();
    MIMIC_RETURN_IF_ERROR(calibrator->AddFrame(frame, -1, true));
    if (calibrator->last_use() == FrameUse::kKept) {
      // The observer reads every kept frame, around the tracked face (a
      // full-frame search for a small face upsamples the whole frame).
      // Every frame: reading every other one halved the blinks among the
      // labels, and blink F1 fell from 0.89 to 0.33 on cap13.
      if (observer) {
        const FaceCrop crop = KeptCrop(calibrator->kept().back(), calibrator->tracker());
        const std::optional<Landmarks> landmarks = DetectInCrop(*observer, crop);
        calibrator->SetLandmarks(landmarks);
        if (capture && landmarks && !colour.empty()) {
          capture->Offer(static_cast<int>(kept()) - 1, frame.index, colour, *landmarks);
        }
      }
      dropped_in_row = 0;
      note.clear();
      bar.SetNote(note);
    } else if (++dropped_in_row == note_after) {
      note = calibrator->last_use() == FrameUse::kNoFace ? "waiting for a face…"
                                                         : "face not clearly in view…";
      bar.SetNote(note);
    }
    bar.Update(kept());
    if (on_frame) {
      frame.colour = colour;
      MIMIC_RETURN_IF_ERROR(on_frame(frame, {kept() / fps, needed / fps, note,
                                             &calibrator->last_state(), &calibrator->tracker()}));
    }
  }
  bar.Done();
  const double input_s = n / fps, face_s = kept() / fps;
  const int64_t unusable = calibrator->frames_low_confidence() + calibrator->frames_outside();
  char why[256];
  if (kept() == 0 && unusable == 0) {
    std::snprintf(why, sizeof(why), "no face found in %.1f s of input", input_s);
  } else {
    std::snprintf(why, sizeof(why),
                  "%.1f s of %.1f s of input had the face in view (%lld frames without a face, "
                  "%lld tracked with low confidence, %lld partly outside the image)",
                  face_s, input_s, static_cast<long long>(calibrator->frames_lost()),
                  static_cast<long long>(calibrator->frames_low_confidence()),
                  static_cast<long long>(calibrator->frames_outside()));
  }
  if (kept() < minimum) {
    char line[512];
    std::snprintf(line, sizeof(line),
                  "calibration: %s; it needs %.1f s of frames with the face in view (at least "
                  "%.1f s)%s",
                  why, needed / fps, minimum / fps, n >= limit ? "; gave up waiting" : "");
    return UnusableInput(line);
  }
  if (kept() < needed) {
    MIMIC_LOG_WARN("calibration: %s, less than the %.1f s asked for; calibrating on those", why,
                   needed / fps);
  }
  return Status::Ok();
}

// Records a model-driven calibration: the first `span` seconds of input,
// each frame labelled by its segment.
Status RecordModelDriven(Source& source, const ResolvedSegments& resolved, double span, double fps,
                         Calibrator* calibrator) {
  const int64_t frames_wanted = static_cast<int64_t>(span * fps);
  ProgressBar bar("calibrate (model-driven)", frames_wanted);
  Micros t0 = -1;
  for (int64_t n = 0; n < frames_wanted && !source.AtEnd(); ++n) {
    MIMIC_ASSIGN_OR_RETURN(Frame frame, source.Next());
    if (t0 < 0) t0 = frame.capture_time;
    const double t = (frame.capture_time - t0) * 1e-6;
    MIMIC_RETURN_IF_ERROR(calibrator->AddFrame(frame, resolved.TargetAt(t)));
    bar.Update(n + 1);
  }
  bar.Done();
  return Status::Ok();
}

}  // namespace

void AddSetupFlags(Flags& flags, SetupOptions* o) {
  flags.AddString("input", &o->input,
                  "camera:N, /dev/videoN, a video file, or a folder/glob of images", "SPEC");
  AddCalibrationFlags(flags, &o->calibration);
  flags.AddList("segment", &o->segments,
                "model-driven calibration: the user mimics LABEL between A and B seconds",
                "A-Bs=LABEL");
  flags.AddBool("no-appearance", &o->no_appearance,
                "keep and save no picture of the face (the far face stays generic)");
  flags.AddString("appearance", &o->appearance_file,
                  "the far face wears this picture's face instead of the camera's", "FILE");
  flags.AddString("roi", &o->roi, "initial face window instead of the face cascade", "X,Y,W,H");
  flags.AddString("coupling", &o->coupling, "decoupled (per region) or full_face", "MODE");
  flags.AddDouble("theta", &o->theta, "view clustering threshold (paper: 0.7)");
  flags.AddBool("online-views", &o->online_views,
                "learn views of new expressions during the call (landmark-taught calibration; "
                "--no-online-views keeps the calibrated views)");
  flags.AddBool("observed-face", &o->observed_face,
                "read the lids, head pose and smile from the landmark observer on every frame "
                "(landmark-taught calibration or its profile; --no-observed-face: from the views "
                "alone)");
  flags.AddString("teacher", &o->teacher,
                  "label-free calibration: landmarks (fit the face model "
                  "to the observed landmarks) or flow (fit it to the optical flow)",
                  "KIND");
  flags.AddString("camera", &o->camera,
                  "camera to use (index or /dev/videoN; --calibrate "
                  "default: 0)",
                  "N|DEV");
  flags.AddString("video", &o->video,
                  "a video file instead of a camera, read at its own frame "
                  "rate as if live",
                  "FILE");
  flags.AddList("expression", &o->expressions,
                "--calibrate: define an expression for --target, NAME=control:value,...", "SPEC");
  flags.AddString("screenshot", &o->screenshot, "--calibrate: write a PNG of the window", "FILE");
  flags.AddDouble("screenshot-at", &o->screenshot_at_s,
                  "--calibrate: seconds into the session to take the screenshot", "S");
}

Status ResolveInput(SetupOptions* o) {
  const int given = !o->input.empty() + !o->camera.empty() + !o->video.empty();
  if (given > 1) return InvalidArgument("give only one of --input, --camera and --video");
  if (!o->camera.empty()) {
    const bool index = o->camera.find_first_not_of("0123456789") == std::string::npos;
    if (!index && o->camera.rfind("/dev/video", 0) != 0) {
      return InvalidArgument("--camera takes an index (0) or a device (/dev/video0), not '" +
                             o->camera + "'");
    }
    o->input = index ? "camera:" + o->camera : o->camera;
  }
  if (!o->video.empty()) o->input = o->video;
  if (o->input.empty() && o->calibration.live) o->input = "camera:0";
  return Status::Ok();
}

Status CheckSetupOutputs(const SetupOptions& o, bool outputs) {
  if (o.calibration.live && !outputs && o.calibration.save_profile.empty()) {
    return InvalidArgument("--calibrate needs --save-profile FILE (or --peer to stream with it)");
  }
  if (o.calibration.live && std::getenv("DISPLAY") == nullptr) {
    return Unavailable(
        "--calibrate shows the expressions in a window and needs a display "
        "(DISPLAY is not set)");
  }
  if (!outputs && o.calibration.save_profile.empty()) {
    return InvalidArgument(
        "nothing to do: give --peer, --record, --csv, --annotated-video or "
        "--save-profile");
  }
  return Status::Ok();
}

namespace {

void LogAppearance(const Appearance& a) {
  std::string shape;
  for (int j = 0; j < kNumConformationParams; ++j) {
    char part[48];
    std::snprintf(part, sizeof(part), "%s%s %.2f", j ? ", " : "", kConformationParamNames[j],
                  a.conformation.*kConformationParams[j]);
    shape += part;
  }
  MIMIC_LOG_INFO(
      "appearance: %s %lld, %dx%d JPEG of %zu bytes, %zu bytes in all; shape: %s; pose: roll "
      "%.3f, yaw %.3f, pitch %.3f rad",
      a.source == AppearanceSource::kCamera ? "frame" : "picture",
      static_cast<long long>(a.source_frame), a.texture_width, a.texture_height, a.jpeg.size(),
      SerializeAppearance(a).size(), shape.c_str(), a.projection.roll, a.projection.yaw,
      a.projection.pitch);
}

// --no-appearance drops any appearance, --appearance FILE puts that
// picture's in; otherwise the profile keeps what it has. `observer` may be
// null (one is loaded for a picture).
Status ChooseAppearance(const SetupOptions& o, LandmarkDetector* observer,
                        profile::Profile* profile) {
  if (o.no_appearance) {
    profile->clear_appearance();
    return Status::Ok();
  }
  if (o.appearance_file.empty()) return Status::Ok();
  std::unique_ptr<LandmarkDetector> own;
  if (observer == nullptr) {
    MIMIC_ASSIGN_OR_RETURN(own, LandmarkDetector::Create());
    observer = own.get();
  }
  MIMIC_ASSIGN_OR_RETURN(const Appearance a, AppearanceFromPicture(o.appearance_file, *observer));
  observer->Reset();
  ToProto(a, profile->mutable_appearance());
  LogAppearance(a);
  return Status::Ok();
}

}  // namespace

StatusOr<SenderSetup> PrepareSender(const SetupOptions& o, const std::atomic<bool>* stop) {
  if (o.input.empty()) return InvalidArgument("--input is required");
  if (o.calibration.live && (!o.calibration.profile.empty() || !o.segments.empty())) {
    return InvalidArgument("--calibrate records a new profile: it takes no --profile or --segment");
  }
  SenderSetup setup;
  MIMIC_ASSIGN_OR_RETURN(setup.source, OpenSource(o.input));
  // Only the label-free recorder hands colour on without keeping it; the
  // live and model-driven ones keep their frames whole.
  // The appearance capture (label-free, landmark-taught) looks at colour too.
  const bool capture_colour = !o.no_appearance && o.appearance_file.empty() &&
                              o.calibration.profile.empty() && o.teacher == "landmarks";
  setup.source->KeepColour((o.keep_colour || capture_colour) && !o.calibration.live &&
                           o.segments.empty());
  MIMIC_LOG_INFO("input: %s (%dx%d, %.3g fps)", setup.source->info().description.c_str(),
                 setup.source->info().width, setup.source->info().height, setup.source->info().fps);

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

  if (!o.calibration.profile.empty()) {
    MIMIC_ASSIGN_OR_RETURN(setup.profile, LoadProfile(o.calibration.profile));
    MIMIC_ASSIGN_OR_RETURN(setup.mapper, MapperFromProfile(setup.profile));
    setup.lids = LidCoupling(setup.profile.lid_coupling());
    if (o.observed_face && setup.profile.has_eye_openings()) {
      setup.eye_aperture = EyeAperture(FromProto(setup.profile.eye_openings().left()),
                                       FromProto(setup.profile.eye_openings().right()));
      LogEyeOpenings(setup.eye_aperture, "profile");
      if (setup.profile.has_mouth_closed()) {
        setup.mouth_aperture = MouthAperture(setup.profile.mouth_closed());
      }
      if (setup.profile.has_mouth_rest_width()) {
        setup.smile_width = SmileWidth(setup.profile.mouth_rest_width());
      }
      if (setup.profile.has_brow_rest_left() && setup.profile.has_brow_rest_right()) {
        setup.brow_level =
            BrowLevel(setup.profile.brow_rest_left(), setup.profile.brow_rest_right());
      }
      if (setup.profile.has_teacher_identity()) {
        StatusOr<LandmarkTeacher> teacher = TeacherFromProfile(setup.profile.teacher_identity());
        if (!teacher.ok()) return teacher.status().WithContext(o.calibration.profile);
        setup.teacher = std::move(*teacher);
        MIMIC_LOG_INFO("profile: the landmark teacher's identity (head pose and smile per frame)");
      }
    }
    StatusOr<std::unique_ptr<Tracker>> tracker = TrackerFromProfile(setup.profile, options.tracker);
    if (!tracker.ok()) return tracker.status().WithContext(o.calibration.profile);
    setup.tracker = std::move(*tracker);
    std::string views;
    for (int r = 0; r < setup.tracker->num_regions(); ++r) {
      views += std::string(r ? ", " : "") + FaceRegionName(static_cast<FaceRegion>(r)) + " " +
               std::to_string(setup.tracker->network(static_cast<FaceRegion>(r)).num_views());
    }
    MIMIC_LOG_INFO("profile %s: %s coupling, face width %.0f px, lids %s, views per region: %s",
                   o.calibration.profile.c_str(), CouplingName(setup.mapper.coupling()),
                   setup.profile.face_width_px(), setup.lids.pull() > 0 ? "coupled" : "independent",
                   views.c_str());
    MIMIC_RETURN_IF_ERROR(ChooseAppearance(o, nullptr, &setup.profile));
    if (!o.calibration.save_profile.empty()) {
      MIMIC_RETURN_IF_ERROR(SaveProfile(setup.profile, o.calibration.save_profile));
      MIMIC_LOG_INFO("wrote profile %s", o.calibration.save_profile.c_str());
    }
    return setup;
  }

  if (o.calibration.live) {
    LiveCalibrationOptions lo;
    lo.calibrator = options;
    lo.calibrator.created_by = "mimic-send --calibrate";
    std::vector<CalibrationTarget> defined;
    for (const auto& spec : o.expressions) {
      MIMIC_ASSIGN_OR_RETURN(CalibrationTarget t, ParseTarget(spec));
      defined.push_back(std::move(t));
    }
    for (const auto& name :
         o.calibration.targets.empty() ? DefaultLiveTargets() : o.calibration.targets) {
      const auto own = std::find_if(defined.begin(), defined.end(),
                                    [&](const CalibrationTarget& t) { return t.name == name; });
      if (own != defined.end()) {
        lo.targets.push_back(*own);
        continue;
      }
      StatusOr<CalibrationTarget> t = BuiltinTarget(name);
      if (!t.ok()) return InvalidArgument("--target: " + t.status().message());
      lo.targets.push_back(std::move(*t));
    }
    lo.session.countdown_s = o.calibration.countdown_s;
    lo.session.hold_s = o.calibration.hold_s;
    // The user is still moving into the expression at first.
    lo.session.settle_s = o.calibration.hold_s / 4;
    lo.screenshot = o.screenshot;
    lo.screenshot_at_s = o.screenshot_at_s;
    MIMIC_ASSIGN_OR_RETURN(LiveCalibration live,
                           RunLiveCalibration(std::move(setup.source), lo, stop));
    setup.mapper = std::move(live.result.mapper);
    setup.profile = std::move(live.result.profile);
    setup.tracker = std::move(live.tracker);
    setup.source = std::move(live.source);
    if (!o.calibration.save_profile.empty())
      MIMIC_RETURN_IF_ERROR(SaveProfile(setup.profile, o.calibration.save_profile));
    const auto& v = live.result.views;
    std::printf(
        "%s: %lld frames (%lld without a face, %lld dropped), %lld labelled; "
        "views: face %d, eyes %d/%d, brows %d/%d, mouth %d; %zu targets; %s coupling\n",
        o.calibration.save_profile.empty() ? "profile (not saved)"
                                           : o.calibration.save_profile.c_str(),
        static_cast<long long>(live.frames_seen), static_cast<long long>(live.frames_lost),
        static_cast<long long>(live.frames_skipped), static_cast<long long>(live.frames_kept), v[0],
        v[1], v[2], v[3], v[4], v[5], lo.targets.size(), CouplingName(options.coupling));
    std::string per_target;
    for (size_t i = 0; i < lo.targets.size(); ++i) {
      per_target +=
          (i ? ", " : "") + lo.targets[i].name + " " + std::to_string(live.frames_per_target[i]);
    }
    std::printf("frames recorded per expression: %s\n", per_target.c_str());
    std::fflush(stdout);
    if (!IsLive(o.input)) {
      MIMIC_ASSIGN_OR_RETURN(setup.source, OpenSource(o.input));
      setup.tracker->Relocalize();
    }
    return setup;
  }

  if (!(o.calibration.calibrate_seconds > 0 && o.calibration.calibrate_seconds <= 600)) {
    return InvalidArgument("--calibrate-seconds must be in (0, 600]");
  }
  // Model-driven labels, if any; none: label-free (taught or user-driven).
  MIMIC_ASSIGN_OR_RETURN(const ResolvedSegments resolved, ResolveSegments(o.segments));
  const std::vector<LabelledSegment>& segments = resolved.segments;
  const std::vector<CalibrationTarget>& targets = resolved.targets;
  const bool model_driven = !segments.empty();
  if (o.teacher != "landmarks" && o.teacher != "flow") {
    return InvalidArgument("--teacher must be landmarks or flow");
  }
  const bool taught = !model_driven && o.teacher == "landmarks";
  // The taught calibration and the online learner read only the tracked
  // regions of its frames (user-driven flow reads more of the face).
  options.crop_frames = taught;
  std::unique_ptr<LandmarkDetector> observer;
  if (taught) {
    StatusOr<std::unique_ptr<LandmarkDetector>> made = LandmarkDetector::Create();
    if (!made.ok()) return made.status().WithContext("landmark observer");
    observer = std::move(*made);
  }
  const double span = model_driven
                          ? std::max(o.calibration.calibrate_seconds, segments.back().end_s)
                          : o.calibration.calibrate_seconds;

  MIMIC_ASSIGN_OR_RETURN(std::unique_ptr<Calibrator> calibrator, Calibrator::Create(options));
  std::optional<AppearanceCapture> capture;
  if (taught && capture_colour) capture.emplace();
  const bool live = IsLive(o.input);
  const double fps = setup.source->info().fps > 0 ? setup.source->info().fps : 30.0;
  if (model_driven) {
    // The segments are times in the input: the span is wall time, and
    // frames without a usable face in it are dropped.
    MIMIC_RETURN_IF_ERROR(
        AsInputFailure(RecordModelDriven(*setup.source, resolved, span, fps, calibrator.get())));
  } else {
    MIMIC_RETURN_IF_ERROR(AsInputFailure(
        RecordUserDriven(*setup.source, o.calibration.calibrate_seconds, fps, observer.get(),
                         calibrator.get(), o.on_calibration_frame, capture ? &*capture : nullptr)));
    if (live) setup.source->KeepColour(o.keep_colour);
    if (observer && !o.online_views) {
      // The shape predictor is ~100 MB in small blocks; streaming without
      // online views does not need it (--teacher-blend loads its own), so
      // give the pages back.
      observer.reset();
      malloc_trim(0);
    }
  }
  MIMIC_LOG_INFO(
      "calibration: %lld frames of input, %lld kept; dropped: %lld without a face, "
      "%lld tracked with low confidence, %lld partly outside the image",
      static_cast<long long>(calibrator->frames_seen()),
      static_cast<long long>(calibrator->kept().size()),
      static_cast<long long>(calibrator->frames_lost()),
      static_cast<long long>(calibrator->frames_low_confidence()),
      static_cast<long long>(calibrator->frames_outside()));
  ProgressBar fit("fit", 1);
  auto progress = [&fit](int64_t done, int64_t total) {
    (void)total;
    fit.Update(done);
  };
  StatusOr<CalibrationResult> result = model_driven
                                           ? calibrator->FinishModelDriven(targets, progress)
                                       : taught ? calibrator->FinishTaught(progress)
                                                : calibrator->FinishUserDriven(progress);
  fit.Done();
  // Every flag was checked before recording: what fails now, failed on the
  // video's content.
  if (!result.ok()) return AsInputFailure(result.status().WithContext("calibration failed"));
  if (capture && result->teacher) {
    // Without an appearance the far face is the generic one: not a failure.
    StatusOr<Appearance> a = capture->Finish(result->taught, result->teacher->usual_yaw(),
                                             result->teacher->usual_pitch());
    if (a.ok()) {
      ToProto(*a, result->profile.mutable_appearance());
      LogAppearance(*a);
    } else {
      MIMIC_LOG_WARN("%s; the far face stays generic", a.status().message().c_str());
    }
  }
  MIMIC_RETURN_IF_ERROR(ChooseAppearance(o, observer.get(), &result->profile));
  if (taught && o.online_views && observer) {
    observer->Reset();
    MIMIC_ASSIGN_OR_RETURN(setup.learner,
                           OnlineLearner::Create(*calibrator, *result, calibrator->tracker(),
                                                 result->mapper, std::move(observer)));
  }
  if (taught) {
    std::vector<MotorVector> labels;
    for (const TeacherFit& f : result->taught) {
      if (f.trusted) labels.push_back(f.y);
    }
    setup.lids = LidCoupling::FromLabels(labels);
    if (setup.lids.pull() > 0) MIMIC_LOG_INFO("calibration: the lids moved together; coupled");
    result->profile.set_lid_coupling(setup.lids.pull());
    // Stored with --no-observed-face too: the profile may be streamed either way.
    std::vector<float> left, right, mouth_open, mouth_width, brow_left, brow_right;
    for (const CalibrationFrame& f : calibrator->kept()) {
      if (!f.landmarks) continue;
      const ObserverSignals s = Measure(*f.landmarks);
      left.push_back(s.ear_l);
      right.push_back(s.ear_r);
      mouth_open.push_back(s.mouth_open);
      mouth_width.push_back(s.mouth_width);
      brow_left.push_back(s.brow_l);
      brow_right.push_back(s.brow_r);
    }
    const EyeAperture eyes = EyeAperture::FromCalibration(left, right);
    if (eyes.valid()) {
      LogEyeOpenings(eyes, "calibration");
      ToProto(eyes.left(), result->profile.mutable_eye_openings()->mutable_left());
      ToProto(eyes.right(), result->profile.mutable_eye_openings()->mutable_right());
      if (o.observed_face) setup.eye_aperture = eyes;
    }
    const MouthAperture mouth = MouthAperture::FromCalibration(mouth_open);
    if (mouth.valid()) {
      result->profile.set_mouth_closed(mouth.closed());
      if (o.observed_face) setup.mouth_aperture = mouth;
    }
    const SmileWidth smile = SmileWidth::FromCalibration(mouth_width);
    if (smile.valid()) {
      result->profile.set_mouth_rest_width(smile.rest());
      if (o.observed_face) setup.smile_width = smile;
    }
    const BrowLevel brows = BrowLevel::FromCalibration(brow_left, brow_right);
    if (brows.valid()) {
      result->profile.set_brow_rest_left(brows.rest_left());
      result->profile.set_brow_rest_right(brows.rest_right());
      if (o.observed_face) setup.brow_level = brows;
    }
    if (result->teacher) {
      ToProto(result->teacher->person(), result->profile.mutable_teacher_identity());
    }
  }
  setup.mapper = std::move(result->mapper);
  setup.profile = std::move(result->profile);
  setup.teacher = std::move(result->teacher);
  std::string views;
  for (int r = 0; r < kNumFaceRegions; ++r) {
    views += std::string(r ? ", " : "") + FaceRegionName(static_cast<FaceRegion>(r)) + " " +
             std::to_string(result->views[r]);
  }
  MIMIC_LOG_INFO("calibrated (%s): views per region: %s",
                 model_driven ? "model-driven"
                 : taught     ? "landmark-taught"
                              : "user-driven",
                 views.c_str());
  if (!o.calibration.save_profile.empty()) {
    MIMIC_RETURN_IF_ERROR(SaveProfile(setup.profile, o.calibration.save_profile));
    MIMIC_LOG_INFO("wrote profile %s", o.calibration.save_profile.c_str());
  }
  setup.tracker = calibrator->ReleaseTracker();
  setup.tracker->set_learning(false);
  if (!live) {
    setup.source.reset();  // its decoder's frames go before the new one's come
    MIMIC_ASSIGN_OR_RETURN(setup.source, OpenSource(o.input));
    // The stream starts over from the first frame, wherever the face is
    // there (or whether there is one: a clip that opens without a face
    // otherwise reports it "found" where calibration last saw it).
    setup.tracker->Relocalize();
  }
  return setup;
}

StatusOr<AddedStages> AddStages(SenderSetup* setup, double teacher_blend,
                                SenderPipeline& pipeline, bool every_frame_observed) {
  AddedStages added;
  if (teacher_blend > 0) {
    // A copy: the observed face below fits with the same teacher.
    MIMIC_ASSIGN_OR_RETURN(auto blend, TeacherBlendStage::Create(setup->teacher, teacher_blend));
    pipeline.AddStage(std::move(blend));
  }
  added.learned = AddOnlineViews(pipeline, std::move(setup->learner));
  std::unique_ptr<LandmarkDetector> detector;
  if (setup->eye_aperture.valid()) {
    LandmarkDetectorOptions following;
    following.redetect_every = ObservedFaceStage::kRedetectEvery;
    StatusOr<std::unique_ptr<LandmarkDetector>> made = LandmarkDetector::Create(following);
    if (made.ok()) {
      detector = std::move(*made);
    } else {
      // A profile streams without the observer, as it did before it had
      // one: the views read the lids, pose and smile.
      MIMIC_LOG_WARN("observed face off, the views read the face alone: %s",
                     made.status().message().c_str());
    }
  }
  if (detector) {
    LandmarkFitter fitter;
    if (setup->teacher) {
      fitter = [teacher = *setup->teacher](const Landmarks& l) -> std::optional<LandmarkFit> {
        const TeacherFit fit = teacher.Fit(l);
        if (!fit.trusted) return std::nullopt;
        return LandmarkFit{fit.y};
      };
    }
    // The loop waits for the frame's landmarks at most 60 % of a frame
    // interval, leaving the rest for the analysis and the encoder. Off the
    // clock it waits for them: with online views learning beside it, a
    // file read at full speed otherwise got its own landmarks on 54 of
    // cap12's 1337 frames (docs/perception.md, "The far face's pitch").
    // The bound only stops a stuck observer from stalling the run.
    const std::chrono::microseconds wait =
        every_frame_observed ? std::chrono::microseconds(std::chrono::seconds(5))
                             : std::chrono::microseconds(pipeline.frame_interval_us() * 6 / 10);
    auto stage = std::make_unique<ObservedFaceStage>(
        std::make_unique<FrameObserver>(std::move(detector), std::move(fitter)),
        setup->eye_aperture, setup->mouth_aperture, setup->brow_level, setup->smile_width, wait);
    added.observed = stage.get();
    pipeline.AddStage(std::move(stage));
    std::string what = "the lids";
    if (setup->mouth_aperture.valid()) what += ", the jaw";
    if (setup->brow_level.valid()) what += ", the brows' height";
    if (setup->smile_width.valid()) what += ", the smile";
    if (setup->teacher) what += setup->smile_width.valid() ? ", head pose and the smile's sides"
                                                            : ", head pose and the smile";
    MIMIC_LOG_INFO("observed face: %s from the landmark observer on every frame", what.c_str());
  }
  if (setup->lids.pull() > 0) pipeline.AddStage(std::make_unique<LidCouplingStage>(setup->lids));
  return added;
}

}  // namespace mimic
