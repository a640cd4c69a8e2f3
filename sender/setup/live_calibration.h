// Live model-driven calibration (paper §5) in front of a camera: the user
// is shown each target expression rendered on the face model with a
// countdown, mimics it, and holds it while frames are recorded; then the
// views are clustered, pairs (X_i, Y_i) formed and the interpolators
// fitted (Calibrator), with a progress display throughout.
//
// This is the app-side driver: it owns the threads and the window. The
// session's timing is ModelDrivenSession's (sender/calib/session.h), the
// recording and fitting the Calibrator's; the picture is
// CalibrationScreen's, shown in an ImageWindow.
//
// Threads: a capture thread reads the source into a short queue (when the
// analysis falls behind by more than the queue, the oldest frames are
// dropped and counted); a video file is read at its own frame rate, as if
// it were a camera. The main thread analyses every queued frame, then
// renders the target face (a hidden FaceRenderer), draws and shows the
// screen.
//
// Time: the session clock starts at the first frame in which the face is
// found; a frame belongs to the target whose recorded part of the hold
// contains its capture time (steady clock, taken when the capture thread
// got the frame).
//
// Aborting (Esc, Q, the window's close button, or `stop` becoming true,
// e.g. on Ctrl-C) returns an error and nothing is fitted; the caller
// writes no profile.
//
// Thread-safety: call from the main thread (GLFW).
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "common/base/status.h"
#include "sender/calib/calibrator.h"
#include "sender/calib/session.h"
#include "sender/capture/source.h"

namespace mimic {

struct LiveCalibrationOptions {
  CalibratorOptions calibrator;
  std::vector<CalibrationTarget> targets;
  SessionOptions session;
  bool pace_files = true;  // read a file at its frame rate (false: as fast as analysed)
  int width = 1200;        // window size, pixels
  int height = 700;
  std::string title = "Mimic calibration";
  // A PNG of the window (glReadPixels) once the session clock passes
  // screenshot_at_s; empty = none.
  std::string screenshot;
  double screenshot_at_s = 0;
  // Seconds to wait for the first face before giving up (0 = forever).
  double find_face_timeout_s = 0;
};

struct LiveCalibration {
  CalibrationResult result;
  std::unique_ptr<Tracker> tracker;  // learning off: the sender's tracker for the profile
  std::unique_ptr<Source> source;    // handed back, positioned after the session
  int64_t frames_seen = 0;           // analysed
  int64_t frames_lost = 0;           // analysed, no face
  int64_t frames_kept = 0;           // recorded in a hold
  int64_t frames_skipped = 0;        // dropped: the analysis fell behind
  std::vector<int> frames_per_target;
  double session_s = 0;
  bool screenshot_written = false;
};

StatusOr<LiveCalibration> RunLiveCalibration(std::unique_ptr<Source> source,
                                             const LiveCalibrationOptions& options,
                                             const std::atomic<bool>* stop = nullptr);

// The default targets of a live session: the paper's (neutral, smile,
// surprise) and what the decoupled regions need (frown, jaw, pucker, blink).
std::vector<std::string> DefaultLiveTargets();

}  // namespace mimic
