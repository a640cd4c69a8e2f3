// SenderSetup: everything mimic-send (and mimic-call's sender) needs before
// the first frame is streamed — the opened source, the tracker with its
// views, and the mapper — either loaded from a saved profile or calibrated
// on the first seconds of the input itself.
//
// Calibration on the input (paper §5):
//   - with --segment A-Bs=LABEL flags: model-driven; each segment says which
//     built-in target expression the user was making;
//   - without: label-free; views are clustered over the calibration span,
//     the landmark observer (sender/observe) reads every frame, and the
//     landmark teacher labels the frames with the activations whose model
//     landmarks match the observed ones (Calibrator::FinishTaught); with
//     --teacher flow, each view's activations are instead fitted to the
//     optical flow from the neutral (first) view (user-driven, paper §5).
// Only frames with a usable face are calibration frames (Calibrator::
// AddFrame); label-free, the seconds asked for count over those, so the
// calibration waits for a face that is not there yet (at most 60 s of
// input, or 5x the seconds asked for) and fails with kUnusableInput (exit
// 1) when the input ends or the wait runs out with under 2 s of them.
// A video file is then reopened so the stream starts at its first frame; a
// camera simply continues.
//
// Live (--calibrate, live_calibration.h): model-driven in front of the
// camera — a window shows each target expression on the face model with a
// countdown while the user mimics it; the fitted profile is saved to
// --save-profile and a summary line printed on stdout. Closing the window
// (or Esc/Q, or Ctrl-C through `stop`) aborts with an error and writes
// nothing.
//
// Thread-safety: not thread-safe; called once on the main thread.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/base/flags.h"
#include "common/base/status.h"
#include "proto/mimic/profile.pb.h"
#include "sender/calib/landmark_teacher.h"
#include "sender/capture/source.h"
#include "sender/map/mapper.h"
#include "sender/setup/calibration_flags.h"
#include "sender/track/tracker.h"

#include "sender/map/lid_coupling.h"
#include "sender/observe/brow_level.h"
#include "sender/observe/eye_aperture.h"
#include "sender/observe/mouth_aperture.h"
#include "sender/observe/smile_width.h"

namespace mimic {

class OnlineLearner;
class ObservedFaceStage;
class OnlineViewsStage;
class SenderPipeline;

// One frame of a label-free calibration as it is recorded: the face
// seconds kept so far of those asked for, what it waits for ("" while it
// keeps frames) and what the tracker saw (mimic-send's preview shows it).
struct CalibrationProgress {
  double kept_s = 0, needed_s = 0;
  std::string note;
  const PerceptualState* state = nullptr;
  const Tracker* tracker = nullptr;
};
using CalibrationFrameHandler = std::function<Status(const Frame&, const CalibrationProgress&)>;

struct SetupOptions {
  std::string input;                  // source spec (OpenSource)
  CalibrationFlags calibration;       // profile, or how to calibrate (calibration_flags.h)
  std::vector<std::string> segments;  // model-driven labels (A-Bs=LABEL)
  std::string roi;                    // X,Y,W,H initial face window
  std::string coupling = "decoupled";
  // Label-free calibration's teacher: "landmarks" (the observer's
  // landmarks fitted by the face model, landmark_teacher.h) or "flow" (the
  // optical flow between views, user_driven.h).
  std::string teacher = "landmarks";
  double theta = 0.7;
  // Views learned during the call (sender/learn/online_learner.h), on a
  // landmark-taught calibration.
  bool online_views = true;
  // The landmark observer on every frame for the lids and the slow
  // controls (observed_face_stage.h), with a landmark-taught calibration
  // or a profile from one; off: the views' read-out (and the online
  // learner's fits) alone.
  bool observed_face = true;
  bool progress = true;
  std::string camera;  // --camera N or /dev/videoN: sets input
  std::string video;   // --video FILE: sets input
  // Live model-driven calibration (--calibrate).
  std::vector<std::string> expressions;  // NAME=control:value,... for --target
  std::string screenshot;
  double screenshot_at_s = 0;
  // Every frame of a label-free calibration (may be empty); an error stops
  // it. With `keep_colour`, its frames carry their colour
  // (Source::KeepColour) for the handler; calibration keeps none of it.
  CalibrationFrameHandler on_calibration_frame;
  bool keep_colour = false;
  // The person's own face for the far end (sender/appearance): captured
  // from the landmark-taught calibration's most neutral frame, unless
  // `no_appearance` (no pixels kept or saved; a --profile's is dropped) or
  // `appearance_file` (that picture instead of the camera's).
  bool no_appearance = false;
  std::string appearance_file;
};

void AddSetupFlags(Flags& flags, SetupOptions* options);
// Folds --camera / --video into `input` (one of the three at most); with
// --calibrate and none of them, the first camera.
Status ResolveInput(SetupOptions* options);

// What mimic-send was asked to do, checked before anything opens
// (`outputs`: a peer, recording, CSV or annotated video was given):
// kInvalidArgument for --calibrate with no output and no --save-profile,
// or for nothing to do at all; kUnavailable for --calibrate without a
// display.
Status CheckSetupOutputs(const SetupOptions& options, bool outputs);

struct SenderSetup {
  std::unique_ptr<Source> source;
  std::unique_ptr<Tracker> tracker;
  Mapper mapper;
  profile::Profile profile;
  // Landmark-taught calibration on the input: its teacher, with the
  // person's identity (for --teacher-blend).
  std::optional<LandmarkTeacher> teacher;
  // Views learned during the call (landmark-taught calibration with
  // online_views; null otherwise).
  std::unique_ptr<OnlineLearner> learner;
  // Landmark-taught: both lids pulled together when the person's lids
  // moved together in calibration (lid_coupling.h).
  LidCoupling lids;
  // Landmark-taught with lids = landmarks: the person's eye openings,
  // for the observed lids (not valid() otherwise).
  EyeAperture eye_aperture;
  MouthAperture mouth_aperture;  // valid: the observed face sets the jaw
  BrowLevel brow_level;          // valid: the observed face sets the brows' height
  SmileWidth smile_width;        // valid: the observed face sets the smile's level
};

// The stages AddStages added that report at the end (nullptr: not added).
struct AddedStages {
  OnlineViewsStage* learned = nullptr;
  ObservedFaceStage* observed = nullptr;
};

// The stages `setup` asks for, added to `pipeline`: the teacher blend
// (teacher_blend > 0; kInvalidArgument without a landmark-taught
// calibration), the observed lids (loads its own landmark observer), the
// lid coupling, and the online view learner. `every_frame_observed`: a file
// read as fast as it decodes (no clock to keep), so the loop waits for
// each frame's own landmarks instead of 60 % of a frame interval.
StatusOr<AddedStages> AddStages(SenderSetup* setup, double teacher_blend, SenderPipeline& pipeline,
                                bool every_frame_observed = false);

// `stop` (may be null) aborts a live calibration when it becomes true.
StatusOr<SenderSetup> PrepareSender(const SetupOptions& options,
                                    const std::atomic<bool>* stop = nullptr);

}  // namespace mimic
