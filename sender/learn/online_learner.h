// OnlineLearner: views learned during the call (paper §3's clustering rule
// applied online, labelled by the landmark teacher).
//
// The frame loop offers every analysed frame (Offer: cheap, never blocks);
// every sample_every-th frame with a face, or sooner while some region's
// best view scores as low as it rarely did in calibration, its face crop (face_crop.h) goes to a
// worker thread through a queue of two (a full queue drops the frame and
// counts it). The worker:
//   1. finds the landmarks on the crop (LandmarkDetector) and fits them
//      with the calibration's identity (LandmarkTeacher::Fit); an
//      untrusted fit is dropped;
//   2. scores the crop with its own copy of every region's network and
//      keeps crop, scores and label in the SampleStore (seeded with the
//      calibration's trusted frames);
//   3. novelty, per part region (the face region's views place every
//      part's window, so they stay as calibrated): the best view scores
//      under max(theta, the region's 5th percentile of best scores over
//      the calibration frames) AND the
//      label is farther than view_distance from the labels of every view
//      the region has. When min_support other such samples of the last
//      support_window lie within support_radius of this one (one misfit
//      is not an expression), a view is cut from this sample's crop,
//      every stored sample is scored with it, and the region's read-out is
//      refitted (linear_readout.h) over the whole store;
//   4. every refit_every trusted samples, every part region's read-out is
//      refitted over the store (the call's labels keep teaching). The face
//      region's (head yaw and pitch) stays as calibrated.
// Each trusted fit is also kept as the latest taught fit (LatestFit): the
// pipeline streams a few slow controls from it that the views do not
// separate (online_views_stage.h).
// Each change is published as a LearnedUpdate: the regions' new networks
// and the whole new Mapper, consistent with each other. The frame loop
// applies it at a frame boundary (Apply: pointer swaps, no copying of
// views), so a frame is always scored and mapped with one set of views.
//
// Bounds: at most max_views views a region (the tracker's own bound
// included), store_capacity samples (the most redundant go first).
//
// Thread-safety: Offer, Apply and stats() from the frame loop's thread;
// the worker is internal. With options.threaded false, Offer does the
// worker's job inline (tests, deterministic replays).
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "common/base/status.h"
#include "sender/calib/landmark_teacher.h"
#include "sender/capture/frame.h"
#include "sender/learn/sample_store.h"
#include "sender/map/mapper.h"
#include "sender/track/correlation_network.h"

namespace mimic {

class LandmarkDetector;
class Tracker;
class Calibrator;
struct CalibrationResult;

struct OnlineLearnerOptions {
  bool threaded = true;
  int sample_every = 4;        // frames between samples while every region scores >= theta
  int low_sample_every = 2;    // ... while some region scores under theta
  int store_capacity = 400;
  float theta = 0.7f;          // the tracker's clustering threshold
  float view_distance = 0.12f;  // label distance that earns a view
  int min_support = 2;
  float support_radius = 0.2f;
  int support_window = 24;     // recent trusted samples searched for support
  int cooldown = 6;            // trusted samples between two views of one region
  // Each view costs analysis time on every frame: 12 a region took franck
  // from 1.8 to 3.5 ms a frame (load ~10).
  int max_views = 10;
  int refit_every = 48;
  double ridge = 1e-3;         // as CalibratorOptions::taught_ridge
  double max_gain = 1.5;       // as CalibratorOptions::taught_max_gain
};

struct OnlineLearnerStats {
  int64_t offered = 0;      // frames given to the worker
  int64_t dropped_busy = 0;  // samples dropped because the worker was busy
  int64_t labelled = 0;      // trusted teacher fits stored
  int64_t untrusted = 0;     // no landmarks, or a fit the teacher did not trust
  int64_t refits = 0;
  int64_t updates_applied = 0;
  std::array<int, kNumFaceRegions> views_added{};
  int store_size = 0;
};

// The teacher's fit of the latest trusted sample (the motor vector, head
// yaw and pitch relative to the person's usual pose) and its frame.
struct TaughtFit {
  int64_t frame_index = -1;
  MotorVector y;
};

// A change learned by the worker: the networks of the regions it changed
// (nullptr: unchanged) and the mapper that reads the new views.
struct LearnedUpdate {
  std::array<std::unique_ptr<CorrelationNetwork>, kNumFaceRegions> networks;
  Mapper mapper;
};

class OnlineLearner {
 public:
  // From a landmark-taught calibration: its teacher (with the person's
  // identity), the views' labels, and its trusted frames as the store's
  // seed; `tracker` and `mapper` as calibration left them. The detector is
  // the worker's from then on. kInvalidArgument when `result` was not
  // taught.
  static StatusOr<std::unique_ptr<OnlineLearner>> Create(
      const Calibrator& calibrator, const CalibrationResult& result, const Tracker& tracker,
      const Mapper& mapper, std::unique_ptr<LandmarkDetector> detector,
      const OnlineLearnerOptions& options = {});
  ~OnlineLearner();
  OnlineLearner(const OnlineLearner&) = delete;
  OnlineLearner& operator=(const OnlineLearner&) = delete;

  // The frame loop's frame and its tracked state (before Apply).
  void Offer(const Frame& frame, const PerceptualState& state, const Tracker& tracker);
  // Swaps in what the worker learned since the last call, if anything.
  // Returns whether anything changed.
  bool Apply(Tracker* tracker, Mapper* mapper);
  // Waits until every offered sample has been processed (tests, the end of
  // a replay before --save-profile).
  void Drain();

  OnlineLearnerStats stats() const;
  // The latest trusted fit; nullopt before the first.
  std::optional<TaughtFit> LatestFit() const;

 private:
  struct Impl;
  explicit OnlineLearner(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  int since_sample_ = 0;
};

}  // namespace mimic
