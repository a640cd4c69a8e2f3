// Calibration examples: the (X_i, Y_i) pairs an RBF interpolator is fitted
// to (paper §5), and the fit of a whole Mapper from them.
//
// Model-driven (the user mimics shown target expressions): every frame
// recorded while target k was held carries label k; a region's example for
// target k is the mean of its view scores over those frames, paired with
// target k's motor vector restricted to the region's outputs. Averaging
// over the hold suppresses sensor noise and the tracker's jitter; targets
// whose scores coincide in a region (a smile and neutral look the same to
// an eye) are merged by the interpolator, their targets averaged.
//
// Units: X view scores in [-1, 1]; Y activations in [0, 1].
//
// Thread-safety: plain values and pure functions.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "common/base/status.h"
#include "common/motor/motor_set.h"
#include "sender/map/mapper.h"

namespace mimic {

struct CalibrationTarget {
  std::string name;
  MotorVector y = NeutralMotorVector();
};

// One analysed calibration frame.
struct LabelledScores {
  int target = -1;  // index into the targets, -1 = not part of any hold
  std::array<Eigen::VectorXf, kNumFaceRegions> x;
};

// A region's examples: n × d scores, n × m targets over `outputs`.
struct ExampleSet {
  FaceRegion region = FaceRegion::kFace;
  std::vector<int> outputs;
  RowMatrixXf x;
  RowMatrixXf y;
  std::vector<std::string> labels;  // n names, for the profile
  // RMS distance of a frame's scores from its target's mean: how far X
  // wanders while the face holds still (sensor noise, tracking jitter).
  double noise_rms = 0;
};

// Model-driven pairing (see header comment). A region takes part when it
// has scores; frames whose score vector for a region is not of the region's
// final size (views still being added) are skipped for that region.
// Regions with no outputs under `coupling` are left out.
StatusOr<std::vector<ExampleSet>> PairByTarget(const std::vector<CalibrationTarget>& targets,
                                               const std::vector<LabelledScores>& frames,
                                               Coupling coupling);

// A region's score noise over a clip: the median frame-to-frame change of
// its X (the clip mostly holds still) / √2; frames whose X is not `dim`
// long are skipped. 0 with fewer than two such frames.
double ScoreNoise(const std::vector<LabelledScores>& frames, int region, int dim);

// Fits one interpolator per example set and wires them into a Mapper.
// With `noise_ridge`, each region's ridge is options.ridge plus its
// measured noise_rms: examples closer than the scores' own jitter are
// smoothed over instead of interpolated with a slope the noise would
// then drive (the Tikhonov weight has the units of the kernel's values,
// distances in X for the linear ramp).
StatusOr<Mapper> FitMapper(const std::vector<ExampleSet>& sets, Coupling coupling,
                           const RbfOptions& options = {}, bool noise_ridge = false);

}  // namespace mimic
