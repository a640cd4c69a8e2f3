#include "sender/apps/voice_capture.h"

#include <chrono>

#include "common/base/flags.h"
#include "common/base/log.h"

namespace mimic {

void AddVoiceFlags(Flags* flags, VoiceFlags* v) {
  flags->AddString("audio-in", &v->input,
                   "send your voice too: a WAV file (16-bit PCM at the mode's rate: 8 kHz for "
                   "Codec2, 16 kHz for Opus), or 'device' / 'device:N' for a sound card",
                   "SPEC");
  flags->AddString("audio-mode", &v->mode, "speech codec: " + AudioModeList(), "MODE");
  flags->AddInt("opus-bitrate", &v->opus_bps, "Opus target rate, 6000..16000 bit/s");
  flags->AddBool("no-audio", &v->no_audio, "send no voice (the face only)");
}

StatusOr<std::unique_ptr<VoiceCapture>> OpenVoiceCapture(const VoiceFlags& f, bool loop,
                                                         const Clock& clock) {
  const std::optional<AudioMode> mode = ParseAudioMode(f.mode);
  if (!mode || *mode == AudioMode::kNone)
    return InvalidArgument("--audio-mode must be one of " + AudioModeList() + ", got '" + f.mode +
                           "'");
  if (f.no_audio || f.input.empty()) return std::unique_ptr<VoiceCapture>();
  StatusOr<std::unique_ptr<VoiceCapture>> v =
      VoiceCapture::Open({.input = f.input,
                          .mode = *mode,
                          .opus_bps = static_cast<int>(f.opus_bps),
                          .loop = loop},
                         clock);
  if (!v.ok() && v.status().code() == StatusCode::kUnavailable) {
    MIMIC_LOG_WARN("voice: %s; the call goes on without audio", v.status().message().c_str());
    return std::unique_ptr<VoiceCapture>();
  }
  return v;
}

StatusOr<std::unique_ptr<VoiceCapture>> VoiceCapture::Open(const VoiceCaptureOptions& o,
                                                           const Clock& clock) {
  std::unique_ptr<VoiceCapture> v(new VoiceCapture(o, clock));
  MIMIC_ASSIGN_OR_RETURN(v->encoder_, VoiceEncoder::Create(o.mode, o.opus_bps));
  const AudioModeInfo& info = GetAudioModeInfo(o.mode);
  if (IsAudioDeviceSpec(o.input)) {
    MIMIC_ASSIGN_OR_RETURN(v->device_, AudioDevice::Open(o.input, AudioDevice::Direction::kInput,
                                                         info.sample_rate, info.frame_samples));
    return v;
  }
  MIMIC_ASSIGN_OR_RETURN(v->wav_, ReadWav(o.input));
  if (v->wav_.sample_rate != info.sample_rate) {
    return InvalidArgument("--audio-in " + o.input + ": " + std::to_string(v->wav_.sample_rate) +
                           " Hz, but audio mode " + info.name + " codes " +
                           std::to_string(info.sample_rate) + " Hz (ffmpeg -i IN -ar " +
                           std::to_string(info.sample_rate) + " -ac 1 OUT.wav)");
  }
  if (v->wav_.samples.empty()) return InvalidArgument("--audio-in " + o.input + ": no samples");
  return v;
}

VoiceCapture::~VoiceCapture() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void VoiceCapture::Start(SenderLink* link) {
  MIMIC_LOG_INFO("voice: %s from %s", AudioModeName(options_.mode), options_.input.c_str());
  thread_ = std::thread([this, link] { device_ ? RunDevice(link) : RunWav(link); });
}

void VoiceCapture::Send(SenderLink* link, const int16_t* pcm, size_t n, Micros capture_us) {
  for (EncodedAudio& a : encoder_->Push(pcm, n, capture_us)) {
    link->PushAudio(std::move(a));
    ++frames_;
  }
}

void VoiceCapture::RunWav(SenderLink* link) {
  // A microphone delivers a frame once it has been spoken: frame k, whose
  // first sample is at t0 + k·frame, is ready one frame later.
  const AudioModeInfo& info = GetAudioModeInfo(options_.mode);
  const size_t n = info.frame_samples;
  const Micros t0 = clock_.NowMicros();
  size_t at = 0;
  for (uint64_t k = 0; !stop_; ++k) {
    if (at + n > wav_.samples.size()) {
      if (!options_.loop) break;
      at = 0;
    }
    const Micros capture = t0 + static_cast<Micros>(k) * info.frame_us();
    const Micros ready = capture + info.frame_us();
    while (!stop_ && clock_.NowMicros() < ready) {
      std::this_thread::sleep_for(std::chrono::microseconds(
          std::min<Micros>(ready - clock_.NowMicros(), 20'000)));
    }
    Send(link, wav_.samples.data() + at, n, capture);
    at += n;
  }
}

void VoiceCapture::RunDevice(SenderLink* link) {
  const AudioModeInfo& info = GetAudioModeInfo(options_.mode);
  std::vector<int16_t> buf(info.frame_samples);
  while (!stop_) {
    const Status s = device_->Read(buf.data(), buf.size());
    if (!s.ok()) {
      MIMIC_LOG_WARN("voice: %s; the call goes on without audio", s.message().c_str());
      return;
    }
    Send(link, buf.data(), buf.size(), clock_.NowMicros() - info.frame_us());
  }
}

}  // namespace mimic
