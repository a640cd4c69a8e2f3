// StillActorSource: a synthetic actor made from a real photograph, for
// tests with known answers before (and besides) the rendered face model.
// Each frame is the still's face placed at a scripted pose (translation,
// scale, in-plane roll), optionally deformed into a smile or a surprise by
// a smooth backward warp of mouth, cheeks, brows and jaw (plus the dark
// mouth opening of a surprise), then lit with a gain/offset and sensor
// noise:
//     pixel(q) = clamp(gain * scene(W^-1(q)) + offset + n),  n ~ N(0, sigma²)
// where scene is the still's grey levels mapped linearly into [40, 190] (a
// well-exposed face, so the lighting changes under test do not clip) and W
// is the similarity transform of the pose. Every frame carries its
// GroundTruth (pose in output pixels, lighting; y holds the expression
// amounts in kZygomaticMajorL/R (smile) and kFrontalisInnerL/R (surprise)).
//
// Thread-safety: not thread-safe; one owner.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "sender/capture/source.h"

namespace mimic {

struct ActorState {
  TruePose pose;          // pose.tx/ty in output pixels; scale 1 = face_width_px wide
  float smile = 0.0f;     // [0, 1]
  float surprise = 0.0f;  // [0, 1]
  float gain = 1.0f;
  float offset = 0.0f;  // grey levels
  float noise_sigma = 0.0f;
};

struct StillActorOptions {
  std::string image_path;  // any image OpenCV reads; used in grey
  // The face window in the still (pixels). Empty: found with the OpenCV
  // frontal-face cascade (`cascade_path`).
  cv::Rect face_in_still;
  std::string cascade_path = "/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml";
  int width = 320;  // output frame size
  int height = 240;
  float face_width_px = 110.0f;  // face window width in the output at scale 1
  double fps = 30.0;
  int64_t frame_count = 100;
  uint64_t seed = 1;                                // sensor-noise generator
  std::function<ActorState(int64_t index)> script;  // required
};

class StillActorSource final : public Source {
 public:
  static StatusOr<std::unique_ptr<StillActorSource>> Open(StillActorOptions options);

  StatusOr<Frame> Next() override;
  bool AtEnd() const override { return next_ >= options_.frame_count; }
  const SourceInfo& info() const override { return info_; }

  // The frame for `state` without advancing the stream (for tests that probe
  // one condition at a time).
  Frame Render(const ActorState& state, int64_t index = 0);
  // The face window in the still, as used.
  const cv::Rect& face_in_still() const { return options_.face_in_still; }

 private:
  StillActorSource(StillActorOptions options, cv::Mat scene, SourceInfo info);

  StillActorOptions options_;
  cv::Mat scene_;  // CV_32F, grey levels in [40, 190]
  SourceInfo info_;
  int64_t next_ = 0;
  cv::RNG rng_;
};

}  // namespace mimic
