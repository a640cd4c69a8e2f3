// RendererSink: the receiver's GL output as a FrameSink — the face drawn by
// FaceRenderer (a window or an off-screen surface), and optionally each
// frame read back into a fixed-rate video (FixedRateVideo, slots on the
// render clock, encoded on a thread of its own) and/or numbered PNG files.
// Files start with the first played frame, so they line up with the
// sender's input instead of opening with seconds of waiting.
//
// The window's title carries the call's state (FaceFrame::call_state):
// "Mimic — far face — connected: bob (10.0.0.2:40000)", and a window draws
// it over the face too (call_status_card.h): a name tag while connected, a
// card while waiting, after the peer is lost, when the call ended or the
// passphrases differ. Files (video, PNGs) hold the face alone.
//
// Adaptive quality (`adapt`, on in mimic-recv by default): when nothing
// reads frames back (no video, no PNGs, which need the configured size),
// each Show's wall time against the render clock's period (1 / video_fps)
// drives a RenderQuality (receiver/pipeline/render_quality.h), which steps
// multisampling and then resolution down when the renderer falls behind and
// back up with headroom; each change is logged.
//
// Thread-safety: not thread-safe; the thread that created it (it owns the
// GL context).
#pragma once

#include <memory>
#include <string>

#include "common/render/face_renderer.h"
#include "receiver/output/call_status_card.h"
#include "receiver/output/fixed_rate_video.h"
#include "receiver/pipeline/frame_sink.h"
#include "receiver/pipeline/render_quality.h"

namespace mimic {

struct RendererSinkOptions {
  RenderOptions render;
  std::string video_path;   // empty: no video
  double video_fps = 30.0;  // the render clock's rate
  // The video keeps every render, the loop waiting for the encoder when it
  // is behind (an offline replay: the same file whatever the load); else
  // a render the encoder has no room for is dropped, its slots repeating
  // the frame before (FixedRateVideo), and the loop never waits.
  bool video_keeps_every_render = false;
  std::string frames_dir;   // empty: no PNG frames (the directory is made)
  bool adapt = false;       // adaptive quality (above)
};

class RendererSink final : public FrameSink {
 public:
  // kInvalidArgument for a size outside 64x64..4096x4096 or samples outside
  // 1..16; errors from the renderer (no display), ffmpeg or the directory.
  static StatusOr<std::unique_ptr<RendererSink>> Create(const RendererSinkOptions& options);

  Status Show(const FaceFrame& frame) override;
  // The person's face, drawn at each frame's appearance_weight.
  Status SetAppearance(const FaceTexture& texture) override;
  bool ShouldClose() const override { return renderer_->ShouldClose(); }
  // Finishes the video (logs its length); PNGs are written as they come.
  Status Close();

  bool has_video() const { return video_ != nullptr; }
  // Null unless adapting.
  const RenderQuality* quality() const { return quality_.get(); }

 private:
  RendererSink() = default;

  std::unique_ptr<FaceRenderer> renderer_;
  std::unique_ptr<FixedRateVideo> video_;
  std::string frames_dir_;
  double video_fps_ = 30.0;
  std::unique_ptr<RenderQuality> quality_;
  std::string title_, shown_state_;       // the window's title: the call's state
  std::unique_ptr<CallStatusCard> card_;  // window mode, fonts found
  CallStatus shown_card_;
  int card_width_ = 0, card_height_ = 0;  // the framebuffer it was laid out for
  int64_t written_ = 0;
};

}  // namespace mimic
