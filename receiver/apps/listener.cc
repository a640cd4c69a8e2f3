#include "receiver/apps/listener.h"

#include <chrono>

#include "common/base/log.h"

#include "receiver/output/voice_mux.h"
#include "receiver/playout/motor_bundle_decoder.h"

namespace mimic {

StatusOr<std::unique_ptr<Listener>> Listener::Start(NetworkSourceOptions options,
                                                    const Clock& clock,
                                                    const VoiceOutputFlags& voice_flags) {
  std::unique_ptr<Listener> l(new Listener());
  MIMIC_ASSIGN_OR_RETURN(l->voice_, OpenVoiceOutput(voice_flags, clock));
  if (VoiceOutput* voice = l->voice_.get()) {
    // Set once the source exists (below); audio comes only after Start.
    Listener* self = l.get();
    options.on_audio = [voice, self](EncodedAudio&& a, AudioMode m, Micros t) {
      voice->OnAudio(std::move(a), m, t);
      self->source_->pipeline().set_min_offset_us(voice->offset_us());
    };
    auto on_event = options.on_event;
    options.on_event = [voice, self, on_event](const SessionEvent& e) {
      voice->OnSessionEvent(e);
      if (e.kind == SessionEventKind::kConnected || e.kind == SessionEventKind::kPeerRestarted)
        self->source_->pipeline().set_min_offset_us(0);
      if (on_event) on_event(e);
    };
  }
  MIMIC_ASSIGN_OR_RETURN(l->source_,
                         NetworkSource::Create(l->io_, std::move(options),
                                               std::make_unique<MotorBundleDecoder>(), clock));
  l->thread_ = std::thread([p = l.get()] { p->io_.run(); });
  return l;
}

Listener::~Listener() { (void)Close(); }

Status Listener::MuxVoiceInto(const std::string& video, Micros video_start_us) {
  if (video.empty() || !voice_ || !voice_->writes_wav()) return Status::Ok();
  const VoiceStats s = voice_->stats();
  if (s.samples_written == 0 || s.wav_start_us < 0) return Status::Ok();
  if (video_start_us <= 0) return Status::Ok();  // no frame was played: no video
  const double offset_s = static_cast<double>(s.wav_start_us - video_start_us) / 1e6;
  MIMIC_LOG_INFO("voice: into %s, its first sample at %.3f s", video.c_str(), offset_s);
  return MuxVoiceIntoVideo(video, voice_->wav_path(), offset_s);
}

Status Listener::Close() {
  if (source_ && thread_.joinable()) {  // else Create failed (e.g. a busy port): no thread
    source_->Stop("receiver shutting down");
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    io_.stop();
    thread_.join();
  }
  return voice_ ? voice_->Close() : Status::Ok();
}

}  // namespace mimic
