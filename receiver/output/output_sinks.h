// OutputSinks: every output mimic-recv was asked for, as one FrameSink —
// the GL renderer (window, video, PNG frames; unless --render=false) and
// the avatar outputs: VMC over OSC to a UDP receiver (--vmc) and to a
// recording file (--vmc-record), and the browser viewer's feed to Janus
// (--viewer-feed). Options and their flags live here so the
// program stays a parser and one call.
//
// Thread-safety: not thread-safe; the render loop's thread (it owns the GL
// context when rendering).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "common/base/flags.h"
#include "receiver/output/renderer_sink.h"
#include "receiver/output/viewer_feed_sink.h"
#include "receiver/output/vmc_sink.h"

namespace mimic {

struct AvatarOutputOptions {
  bool render = true;               // draw the face with OpenGL
  bool adapt_quality = true;        // RendererSinkOptions::adapt
  std::string vmc;                  // HOST[:PORT]; empty: none
  std::string vmc_record;           // FILE; empty: none
  std::string vmc_names = "arkit";  // arkit | vrm
  std::string viewer_feed;          // HOST[:PORT] of Janus's data port; empty: none
};

void AddAvatarOutputFlags(Flags& flags, AvatarOutputOptions* options);

class OutputSinks final : public FrameSink {
 public:
  // kInvalidArgument for a bad --vmc address or --vmc-names, or no output
  // at all; errors from the renderer and the files.
  static StatusOr<std::unique_ptr<OutputSinks>> Open(const RendererSinkOptions& render,
                                                     const AvatarOutputOptions& avatar);

  Status Show(const FaceFrame& frame) override;
  Status SetAppearance(const FaceTexture& texture) override;
  bool ShouldClose() const override { return renderer_ && renderer_->ShouldClose(); }
  // Finishes the video and the recording (renamed into place).
  Status Close();

 private:
  OutputSinks() = default;

  std::unique_ptr<RendererSink> renderer_;
  std::vector<std::unique_ptr<VmcSink>> vmc_;
  std::unique_ptr<ViewerFeedSink> viewer_;
};

}  // namespace mimic
