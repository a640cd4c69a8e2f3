#include "receiver/output/renderer_sink.h"

#include <cstdio>
#include <utility>

#include "common/base/clock.h"
#include "common/base/file.h"
#include "common/base/log.h"
#include "common/render/png.h"

namespace mimic {

StatusOr<std::unique_ptr<RendererSink>> RendererSink::Create(const RendererSinkOptions& o) {
  const int w = o.render.width, h = o.render.height;
  if (w < 64 || h < 64 || w > 4096 || h > 4096) {
    return InvalidArgument("--size must be between 64x64 and 4096x4096");
  }
  if (o.render.samples < 1 || o.render.samples > 16) {
    return InvalidArgument("--samples must be in 1..16");
  }
  std::unique_ptr<RendererSink> s(new RendererSink());
  if (!o.frames_dir.empty()) MIMIC_RETURN_IF_ERROR(MakeDirs(o.frames_dir));
  s->frames_dir_ = o.frames_dir;
  s->video_fps_ = o.video_fps;
  s->title_ = o.render.title;
  MIMIC_ASSIGN_OR_RETURN(s->renderer_, FaceRenderer::Create(o.render));
  if (o.render.mode == DisplayMode::kWindow) {
    auto card = CallStatusCard::Create();
    if (card.ok()) {
      s->card_ = std::move(*card);
    } else {  // the title still says it
      MIMIC_LOG_WARN("no call status in the window: %s", card.status().message().c_str());
    }
  }
  // The video's time axis is the stream's (VideoAxis): a slot no render
  // showed repeats the frame before it, and slot k stands for the input's
  // instant start + k·period, whatever the playout delay did.
  if (!o.video_path.empty()) {
    MIMIC_ASSIGN_OR_RETURN(
        s->video_,
        FixedRateVideo::Open(
            o.video_path, {.width = o.render.width, .height = o.render.height, .fps = o.video_fps},
            o.video_keeps_every_render ? FixedRateVideo::WhenBehind::kWait
                                       : FixedRateVideo::WhenBehind::kFold));
  }
  if (o.adapt && o.video_path.empty() && o.frames_dir.empty()) {
    s->quality_ = std::make_unique<RenderQuality>(s->renderer_->samples());
  }
  return s;
}

Status RendererSink::SetAppearance(const FaceTexture& texture) {
  return renderer_->SetTexture(texture);
}

Status RendererSink::Show(const FaceFrame& frame) {
  const Clock& clock = SteadyClock::Get();
  const Micros begin = clock.NowMicros();
  renderer_->SetTextureWeight(frame.appearance_weight);
  MIMIC_RETURN_IF_ERROR(renderer_->Render(frame.mesh, frame.motor));
  if (frame.video_us >= 0 && (video_ || !frames_dir_.empty())) {
    MIMIC_ASSIGN_OR_RETURN(RgbImage image, renderer_->ReadImage());
    if (!frames_dir_.empty()) {
      char name[64];
      std::snprintf(name, sizeof(name), "/face_%06lld.png", static_cast<long long>(written_));
      MIMIC_RETURN_IF_ERROR(WritePng(frames_dir_ + name, image));
    }
    if (video_) MIMIC_RETURN_IF_ERROR(video_->Add(std::move(image), frame.video_us));
    ++written_;
  }
  if (frame.call_state != shown_state_) {
    shown_state_ = frame.call_state;
    renderer_->SetTitle(title_ + (shown_state_.empty() ? "" : " — " + shown_state_));
  }
  if (card_) {
    int w = 0, h = 0;
    renderer_->FramebufferSize(&w, &h);
    if (frame.call.phase != shown_card_.phase || frame.call.text != shown_card_.text ||
        w != card_width_ || h != card_height_) {
      shown_card_ = frame.call;
      card_width_ = w, card_height_ = h;
      const StatusCardImage card = card_->Draw(frame.call, w, h);
      MIMIC_RETURN_IF_ERROR(renderer_->SetOverlay(card.image, card.x, card.y));
    }
  }
  renderer_->Present();
  if (quality_) {
    const Micros end = clock.NowMicros();
    const Micros period = static_cast<Micros>(1e6 / video_fps_);
    if (quality_->Observe(end - begin, period, end)) {
      const RenderLevel& l = quality_->level();
      MIMIC_RETURN_IF_ERROR(renderer_->SetQuality(l.samples, l.scale));
      MIMIC_LOG_INFO("render quality: %s (median render %.1f ms of a %.1f ms frame clock)",
                     DescribeRenderLevel(l).c_str(), quality_->median_us() / 1000.0,
                     period / 1000.0);
    }
  }
  return Status::Ok();
}

Status RendererSink::Close() {
  if (!video_) return Status::Ok();
  // An encoder slower than real time leaves frames to write after the
  // last render; say so, as finishing them takes that long.
  const int64_t waiting = video_->frames_waiting();
  if (waiting > 2 * video_fps_) {
    MIMIC_LOG_INFO("finishing %s: %lld frames still to encode", video_->path().c_str(),
                   static_cast<long long>(waiting));
  }
  MIMIC_RETURN_IF_ERROR(video_->Close());
  MIMIC_LOG_INFO(
      "wrote %s (%lld frames at %.3g fps, %lld of them repeats of a late render; %lld renders "
      "dropped while the encoder was behind)",
      video_->path().c_str(), static_cast<long long>(video_->frames_written()), video_fps_,
      static_cast<long long>(video_->frames_repeated()),
      static_cast<long long>(video_->renders_dropped()));
  return Status::Ok();
}

}  // namespace mimic
