// SmoothingStage: the sender's per-control smoothing filter
// (sender/map/activation_filter.h) as a BeforeEncode stage, so the encoder
// codes — and the far face shows — the smoothed activations. SenderPipeline
// adds it itself when SenderPipelineOptions::smoothing is on (mimic-send
// and mimic-call --smoothing).
//
// Thread-safety: as FrameStage.
#pragma once

#include "sender/map/activation_filter.h"
#include "sender/pipeline/frame_stage.h"

namespace mimic {

class SmoothingStage final : public FrameStage {
 public:
  explicit SmoothingStage(ActivationFilterOptions options) : filter_(options) {}
  void BeforeEncode(MotorFrame* frame) override {
    frame->motor = filter_.Filter(frame->motor, frame->capture_time_us);
  }

 private:
  ActivationFilter filter_;
};

}  // namespace mimic
