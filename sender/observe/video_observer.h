// VideoObserver: runs the landmark observer over every frame of a video (or
// any Source spec: camera, image sequence) and writes its per-frame CSV —
// what mimic-observe does, as a library call the tests can drive.
//
// CSV columns (one row per frame, in order; header line first):
//   frame, time_s, found, mouth_open, mouth_width, ear_l, ear_r, brow_l,
//   brow_r, roll, yaw, pitch, x0, y0, …, x67, y67
// frame is the source's 0-based index, time_s its capture time in seconds
// (file sources: index / the file's fps), found 1 or 0; the signals are
// observation.h's, points are pixels. Fields of a frame without a face (or
// skipped by `every`, or a signal that is not measured) are empty. The file
// appears complete or not at all (written to a temporary, then renamed).
//
// Thread-safety: a function; runs on the caller's thread.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "common/base/status.h"
#include "sender/observe/landmark_detector.h"

namespace mimic {

struct VideoObserverOptions {
  std::string input;  // a Source spec (sender/capture/source.h)
  std::string csv;    // output path
  LandmarkDetectorOptions detector;
  // Fit a rolled face turned upright (upright_detector.h); false: the plain
  // detector, for comparison.
  bool upright = true;
  // Observe every N-th frame only (the others get rows with found = 0 left
  // empty), for a quick look at a long clip.
  int64_t every = 1;
  int64_t max_frames = 0;  // 0 = all
  bool progress = true;    // a progress bar on stderr
};

struct VideoObserverSummary {
  int64_t frames = 0;    // rows written
  int64_t observed = 0;  // frames the detector ran on
  int64_t found = 0;     // frames with a face
  double fps = 0;        // the source's nominal rate (0 if unknown)
  double seconds = 0;    // wall time spent
};

// The header line (without newline) and one row, for writers and tests.
std::string ObserverCsvHeader();
std::string ObserverCsvRow(int64_t frame, double time_s, const std::optional<Landmarks>& face);

// kNotFound / kCorrupt if the input cannot be opened or decoded (naming
// it), kIoError if the CSV cannot be written; kInvalidArgument for bad
// options.
StatusOr<VideoObserverSummary> ObserveVideo(const VideoObserverOptions& options);

}  // namespace mimic
