// Frame: one grey image handed from a Source to the tracker, with the time
// it was captured and its index in the stream. Synthetic sources also hand
// out the ground truth they rendered (motor vector and face pose), so the
// tracker and calibration can be tested against known answers.
//
// Units: grey is CV_8UC1; capture_time is microseconds on the source's
// clock (file-based sources: index / fps from the file, starting at 0);
// TruePose is in image pixels and radians like PerceptualState's transforms.
//
// Thread-safety: a value; cv::Mat shares pixels on copy, so clone() before
// handing a frame to another thread that might outlive the source's buffer.
#pragma once

#include <cstdint>
#include <optional>

#include <opencv2/core.hpp>

#include "common/base/clock.h"
#include "common/motor/motor_set.h"

namespace mimic {

// Where the synthetic face really is: centre of the face window (pixels,
// top-left pixel's centre = (0, 0)), size relative to the reference face,
// in-plane rotation (radians, clockwise +ve).
struct TruePose {
  float tx = 0.0f;
  float ty = 0.0f;
  float scale = 1.0f;
  float roll = 0.0f;
};

struct GroundTruth {
  MotorVector y = MotorVector::Zero();  // activations the face was rendered with
  TruePose pose;
  float gain = 1.0f;         // lighting: pixel = gain * scene + offset (+ noise)
  float offset = 0.0f;       // grey levels
  float noise_sigma = 0.0f;  // grey levels, Gaussian sensor noise
};

struct Frame {
  cv::Mat grey;  // CV_8UC1, never empty for a frame a source returned
  cv::Mat colour;  // CV_8UC3 BGR, only from a colour source asked to (Source::KeepColour)
  Micros capture_time = 0;
  int64_t index = 0;
  std::optional<GroundTruth> truth;  // synthetic sources only
};

}  // namespace mimic
