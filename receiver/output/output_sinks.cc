#include "receiver/output/output_sinks.h"

#include "common/base/log.h"

namespace mimic {

void AddAvatarOutputFlags(Flags& flags, AvatarOutputOptions* o) {
  flags.AddBool("render", &o->render,
                "draw the face with OpenGL (--render=false: avatar outputs only, no display)");
  flags.AddBool("adapt-quality", &o->adapt_quality,
                "when rendering falls behind the frame clock, step multisampling and then "
                "resolution down (and back up with headroom); not with --out-video/--out-frames");
  flags.AddString("vmc", &o->vmc,
                  "send VMC over OSC (blendshapes and the head bone) to a VMC receiver; the "
                  "port defaults to 39539",
                  "HOST[:PORT]");
  flags.AddString("vmc-record", &o->vmc_record,
                  "write the VMC stream to FILE (OSC bundles, length-prefixed)", "FILE");
  flags.AddString("vmc-names", &o->vmc_names,
                  "blendshape names: arkit (the 52 ARKit shapes, Perfect Sync) or vrm (VRM "
                  "presets A I U E O Blink_L Blink_R Joy Angry Sorrow Fun)",
                  "SET");
  flags.AddString("viewer-feed", &o->viewer_feed,
                  "send the browser viewer's stream (JSON datagrams) to the Janus streaming "
                  "mountpoint's data port (docs/viewer.md); the port defaults to 5110",
                  "HOST[:PORT]");
}

StatusOr<std::unique_ptr<OutputSinks>> OutputSinks::Open(const RendererSinkOptions& render,
                                                         const AvatarOutputOptions& avatar) {
  if (avatar.vmc_names != "arkit" && avatar.vmc_names != "vrm") {
    return InvalidArgument("--vmc-names must be arkit or vrm, got '" + avatar.vmc_names + "'");
  }
  const BlendshapeNames names =
      avatar.vmc_names == "arkit" ? BlendshapeNames::kArkit : BlendshapeNames::kVrm;
  std::unique_ptr<OutputSinks> s(new OutputSinks());
  if (!avatar.vmc.empty()) {
    MIMIC_ASSIGN_OR_RETURN(auto out, OpenUdpOut(avatar.vmc, kVmcDefaultPort, "--vmc"));
    s->vmc_.push_back(std::make_unique<VmcSink>(names, std::move(out)));
  }
  if (!avatar.vmc_record.empty()) {
    MIMIC_ASSIGN_OR_RETURN(auto out, OpenVmcRecording(avatar.vmc_record));
    s->vmc_.push_back(std::make_unique<VmcSink>(names, std::move(out)));
  }
  if (!avatar.viewer_feed.empty()) {
    MIMIC_ASSIGN_OR_RETURN(auto out,
                           OpenUdpOut(avatar.viewer_feed, kViewerFeedPort, "--viewer-feed"));
    s->viewer_ = std::make_unique<ViewerFeedSink>(std::move(out));
  }
  if (avatar.render) {
    RendererSinkOptions r = render;
    r.adapt = avatar.adapt_quality;
    MIMIC_ASSIGN_OR_RETURN(s->renderer_, RendererSink::Create(r));
  } else if (s->vmc_.empty() && !s->viewer_) {
    return InvalidArgument(
        "--render=false needs another output (--vmc, --vmc-record, --viewer-feed)");
  } else if (!render.video_path.empty() || !render.frames_dir.empty() ||
             render.render.mode == DisplayMode::kWindow) {
    return InvalidArgument("--render=false cannot write --out-video, --out-frames or --window");
  }
  return s;
}

Status OutputSinks::Show(const FaceFrame& frame) {
  if (renderer_) MIMIC_RETURN_IF_ERROR(renderer_->Show(frame));
  for (auto& v : vmc_) MIMIC_RETURN_IF_ERROR(v->Show(frame));
  if (viewer_) MIMIC_RETURN_IF_ERROR(viewer_->Show(frame));
  return Status::Ok();
}

Status OutputSinks::SetAppearance(const FaceTexture& texture) {
  // The avatar outputs carry activations, not a face: only the GL face
  // draws the person.
  return renderer_ ? renderer_->SetAppearance(texture) : Status::Ok();
}

Status OutputSinks::Close() {
  if (renderer_) MIMIC_RETURN_IF_ERROR(renderer_->Close());
  for (auto& v : vmc_) MIMIC_RETURN_IF_ERROR(v->Close());
  if (viewer_)
    MIMIC_LOG_INFO("viewer feed: %lld frames sent", static_cast<long long>(viewer_->frames()));
  return Status::Ok();
}

}  // namespace mimic
