// FrameStage: a per-frame step plugged into the SenderPipeline, at one of
// three points of every frame (sender_pipeline.h):
//
//   Frame ─► OnFrame ─► Tracker ─► OnTracked ─► Mapper ─► OnMapped ─► easing ─► BeforeEncode ─►
//   encoder
//
//   OnFrame:      the frame as it arrives, before tracking — e.g. handing
//                 it to a worker thread that runs beside the tracker;
//   OnTracked:    every frame with the tracker's state, before mapping —
//                 e.g. an online view learner (it may add views to the
//                 tracker it is given);
//   OnMapped:     the mapper's activations, on frames with a usable face
//                 only — e.g. the landmark teacher's blend;
//   BeforeEncode: the vector about to be encoded, every frame (also while
//                 the face is lost and eased to neutral) — e.g. a
//                 per-control smoothing filter;
//   AfterFrame:   the frame boundary, after the frame was mapped and
//                 encoded — where a stage may swap in new views and the
//                 mapper that reads them (the online view learner), so
//                 one frame is always scored and mapped with one set.
//
// Stages run in the order they were added; a stage overrides only the
// hooks it needs. An OnTracked error stops the pipeline (Process returns
// it). Their time counts as analysis time, except what a stage spent
// waiting for its own worker thread (TakeWaitMicros), reported apart.
//
// Units: activations as in the motor vector; times in microseconds.
// Thread-safety: called on the pipeline's thread only; a stage that works
// on another thread hands its results over itself.
#pragma once

#include "common/base/clock.h"
#include "common/base/status.h"
#include "common/codec/codec_types.h"
#include "common/motor/motor_set.h"
#include "sender/capture/frame.h"
#include "sender/track/perceptual_state.h"

namespace mimic {

class Mapper;
class Tracker;

class FrameStage {
 public:
  virtual ~FrameStage() = default;
  virtual void OnFrame(const Frame& frame) { (void)frame; }
  virtual Status OnTracked(const Frame& frame, const PerceptualState& state, Tracker& tracker) {
    (void)frame, (void)state, (void)tracker;
    return Status::Ok();
  }
  virtual void OnMapped(const Frame& frame, const PerceptualState& state, MotorVector* y) {
    (void)frame, (void)state, (void)y;
  }
  virtual void BeforeEncode(MotorFrame* frame) { (void)frame; }
  virtual void AfterFrame(Tracker& tracker, Mapper& mapper) { (void)tracker, (void)mapper; }
  // Wall time spent this frame blocked on the stage's own worker, then
  // reset; the pipeline counts it as waiting, not analysis.
  virtual Micros TakeWaitMicros() { return 0; }
};

}  // namespace mimic
