// FrameObserver: the landmark observer (LandmarkDetector) on a thread of
// its own, for the frame loop: Submit hands it the current frame, Await
// takes that frame's landmarks when they are ready — so the observer runs
// beside the tracker, and the loop waits only for what is left of it.
//
// One frame at a time: a frame submitted while the previous one is still
// waiting replaces it (counted as skipped); a frame being observed is
// finished. Await(index, timeout) returns frame `index`'s reading as soon
// as it exists, or nullopt after `timeout` (then Latest() still has the
// newest reading of an earlier frame).
//
// A `fitter` given at construction runs on the worker too, on every frame
// with landmarks (the landmark teacher's fit, which would otherwise cost
// the frame loop its time); its result travels with the reading.
//
// The worker keeps the normal priority when the frame loop waits on it
// (Await); a caller that only takes the latest reading may lower it.
//
// Units: frame indices as the caller's; timeouts in microseconds.
// Thread-safety: Submit, Await, Latest and stats from one thread (the frame
// loop); the worker is internal.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>

#include <opencv2/core.hpp>

#include "common/motor/motor_set.h"
#include "sender/observe/landmarks.h"

namespace mimic {

class LandmarkDetector;

// A fitter's motor vector and how far to trust it (0..1).
struct LandmarkFit {
  MotorVector y;
  float confidence = 1.0f;
};

struct ObservedFrame {
  int64_t index = -1;
  std::optional<Landmarks> landmarks;  // nullopt: no face found
  std::optional<LandmarkFit> fit;      // the fitter's, when it gave one
};

// Landmarks to a motor vector, or nullopt when they do not make one (an
// untrusted fit). Called on the worker thread.
using LandmarkFitter = std::function<std::optional<LandmarkFit>(const Landmarks&)>;

enum class ObserverPriority { kNormal, kLowered };

struct FrameObserverStats {
  int64_t submitted = 0;
  int64_t observed = 0;  // frames the detector ran on
  int64_t skipped = 0;   // replaced while waiting
  int64_t found = 0;     // observed frames with a face
  double detect_us = 0;  // wall time in the detector, all frames
  double fit_us = 0;     // wall time in the fitter, all frames
};

class FrameObserver {
 public:
  explicit FrameObserver(std::unique_ptr<LandmarkDetector> detector, LandmarkFitter fitter = {},
                         ObserverPriority priority = ObserverPriority::kNormal);
  ~FrameObserver();
  FrameObserver(const FrameObserver&) = delete;
  FrameObserver& operator=(const FrameObserver&) = delete;

  // `grey` (CV_8UC1) is copied.
  void Submit(int64_t index, const cv::Mat& grey);
  // Frame `index`'s reading, waiting up to `timeout`; nullopt if it was not
  // ready by then (or was skipped).
  std::optional<ObservedFrame> Await(int64_t index, std::chrono::microseconds timeout);
  // The newest reading of any frame; nullopt before the first.
  std::optional<ObservedFrame> Latest() const;
  FrameObserverStats stats() const;

 private:
  struct Worker;
  std::unique_ptr<Worker> worker_;
};

}  // namespace mimic
