// SampleStore: the frames the landmark teacher has labelled — calibration's
// and those labelled during the call — kept as face crops with their
// labels, so each region's read-out can be refitted over all of them after
// a view is added (every sample is scored again with the new view).
//
// Bounded: beyond `capacity` samples, the most redundant one goes — the
// sample whose label lies nearest another sample's — so a rare expression
// seen once stays while a long neutral stretch thins out.
//
// Units: labels are full motor vectors (activations; radians for the head's
// yaw and pitch). Thread-safety: not thread-safe; the learner's worker owns
// it.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "common/motor/motor_set.h"
#include "sender/calib/face_crop.h"

namespace mimic {

struct LabelledSample {
  FaceCrop crop;
  MotorVector label = NeutralMotorVector();
  // Each region's scores on the crop with the networks as they are now
  // (empty: the region was not scored).
  std::array<Eigen::VectorXf, kNumFaceRegions> x;
  int64_t frame_index = 0;
};

class SampleStore {
 public:
  explicit SampleStore(int capacity) : capacity_(capacity) {}

  // Adds `sample`; drops the most redundant one when over capacity.
  void Add(LabelledSample sample);

  int size() const { return static_cast<int>(samples_.size()); }
  int capacity() const { return capacity_; }
  int64_t evicted() const { return evicted_; }
  std::vector<LabelledSample>& samples() { return samples_; }
  const std::vector<LabelledSample>& samples() const { return samples_; }

 private:
  int capacity_;
  std::vector<LabelledSample> samples_;
  int64_t evicted_ = 0;
};

}  // namespace mimic
