#include "receiver/apps/voice_output.h"

#include <algorithm>
#include <chrono>

#include <nlohmann/json.hpp>

#include "common/base/file.h"
#include "common/base/flags.h"
#include "common/base/log.h"

namespace mimic {
namespace {

constexpr Micros kTickUs = 10'000;
constexpr size_t kMaxOffsets = 1 << 18;  // frames (almost 3 h of 40 ms ones): bounded memory

Counters Sum(Counters a, const Counters& b) {
  a.audio_frames_played += b.audio_frames_played;
  a.audio_frames_concealed += b.audio_frames_concealed;
  a.audio_frames_late += b.audio_frames_late;
  a.audio_blocks_refused += b.audio_blocks_refused;
  return a;
}

}  // namespace

void AddVoiceOutputFlags(Flags* flags, VoiceOutputFlags* v) {
  flags->AddString("audio-out", &v->output,
                   "play the sender's voice: to a WAV file (written at exit), or 'device' / "
                   "'device:N' for a sound card; without it no voice is accepted",
                   "SPEC");
  flags->AddInt("audio-jitter-ms", &v->jitter_ms,
                "voice playout allowance beyond the fastest transit (the face waits as long)");
  flags->AddString("audio-stats", &v->stats_json,
                   "write voice counters and mouth-to-ear latency as JSON at exit", "FILE");
  flags->AddBool("no-audio", &v->no_audio, "accept no voice: the sender sends none");
}

StatusOr<std::unique_ptr<VoiceOutput>> OpenVoiceOutput(const VoiceOutputFlags& f,
                                                       const Clock& clock) {
  if (f.no_audio || f.output.empty()) return std::unique_ptr<VoiceOutput>();
  if (f.jitter_ms < 0 || f.jitter_ms > 1000)
    return InvalidArgument("--audio-jitter-ms must be 0..1000, got " + std::to_string(f.jitter_ms));
  VoiceOutputOptions o{.output = f.output, .stats_json = f.stats_json};
  o.playout.jitter_us = f.jitter_ms * 1000;
  StatusOr<std::unique_ptr<VoiceOutput>> v = VoiceOutput::Open(o, clock);
  if (!v.ok() && v.status().code() == StatusCode::kUnavailable) {
    MIMIC_LOG_WARN("voice: %s; the call goes on without audio", v.status().message().c_str());
    return std::unique_ptr<VoiceOutput>();
  }
  return v;
}

StatusOr<std::unique_ptr<VoiceOutput>> VoiceOutput::Open(const VoiceOutputOptions& o,
                                                         const Clock& clock) {
  std::unique_ptr<VoiceOutput> v(new VoiceOutput(o, clock));
  if (IsAudioDeviceSpec(o.output)) {
    // Probe now, so a missing card is one line at start and the receiver
    // grants no audio; the stream is reopened at the session's rate.
    MIMIC_ASSIGN_OR_RETURN(auto probe,
                           AudioDevice::Open(o.output, AudioDevice::Direction::kOutput, 8000, 320));
  }
  v->thread_ = std::thread([p = v.get()] { p->Run(); });
  return v;
}

VoiceOutput::~VoiceOutput() { (void)Close(); }

void VoiceOutput::OnAudio(EncodedAudio&& audio, AudioMode mode, Micros arrival_us) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!playout_ || playout_->mode() != mode) {
    if (playout_) finished_ = Sum(finished_, playout_->counters());
    auto p = AudioPlayout::Create(mode, options_.playout);
    if (!p.ok()) return;
    playout_ = std::move(*p);
    if (stats_.mode == AudioMode::kNone) {
      MIMIC_LOG_INFO("voice: playing %s to %s", AudioModeName(mode), options_.output.c_str());
    }
    stats_.mode = mode;
  }
  playout_->Push(audio, arrival_us);
}

void VoiceOutput::OnSessionEvent(const SessionEvent& e) {
  if (e.kind != SessionEventKind::kConnected && e.kind != SessionEventKind::kPeerRestarted) return;
  std::lock_guard<std::mutex> lock(mu_);
  if (playout_) {
    finished_ = Sum(finished_, playout_->counters());
    playout_.reset();
  }
  offset_ = 0;
}

void VoiceOutput::Emit(const std::vector<int16_t>& pcm, Micros first_play_us) {
  const int rate = GetAudioModeInfo(stats_.mode).sample_rate;
  if (device_ || IsAudioDeviceSpec(options_.output)) return;  // played by Run
  if (wav_.sample_rate == 0) {
    wav_.sample_rate = rate;
    stats_.wav_start_us = first_play_us;
  }
  if (rate != wav_.sample_rate) return;  // a later session at another rate: not in this file
  // Silence for the time no audio played, so the file keeps the timeline.
  const Micros at = stats_.wav_start_us +
                    static_cast<Micros>(wav_.samples.size()) * 1'000'000 / wav_.sample_rate;
  const int64_t gap = (first_play_us - at) * wav_.sample_rate / 1'000'000;
  if (gap > 0) wav_.samples.insert(wav_.samples.end(), static_cast<size_t>(gap), 0);
  wav_.samples.insert(wav_.samples.end(), pcm.begin(), pcm.end());
}

void VoiceOutput::Run() {
  std::vector<int16_t> silence;
  while (!stop_) {
    std::vector<int16_t> pcm;
    Micros first = 0;
    AudioMode mode = AudioMode::kNone;
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (playout_) {
        pcm = playout_->Pull(clock_.NowMicros(), &first);
        mode = playout_->mode();
        if (playout_->active()) {
          offset_ = playout_->face_offset_us();
          const size_t frames = pcm.size() / GetAudioModeInfo(mode).frame_samples;
          for (size_t i = 0; i < frames && offsets_.size() < kMaxOffsets; ++i)
            offsets_.push_back(playout_->offset_us());
        }
        if (!pcm.empty()) Emit(pcm, first);
        stats_.samples_written += pcm.size();
      }
    }
    if (IsAudioDeviceSpec(options_.output) && mode != AudioMode::kNone && !device_failed_) {
      const AudioModeInfo& info = GetAudioModeInfo(mode);
      if (!device_) {
        auto d = AudioDevice::Open(options_.output, AudioDevice::Direction::kOutput,
                                   info.sample_rate, info.frame_samples);
        if (!d.ok()) {
          MIMIC_LOG_WARN("voice: %s; the call goes on without audio", d.status().message().c_str());
          device_failed_ = true;
          continue;
        }
        device_ = std::move(*d);
      }
      // The device's blocking write paces this loop; silence keeps it fed.
      if (pcm.empty()) silence.assign(info.sample_rate * kTickUs / 1'000'000, 0);
      const Status s = pcm.empty() ? device_->Write(silence.data(), silence.size())
                                   : device_->Write(pcm.data(), pcm.size());
      if (!s.ok()) {
        MIMIC_LOG_WARN("voice: %s; the call goes on without audio", s.message().c_str());
        device_failed_ = true;
        device_.reset();
      }
      continue;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(kTickUs));
  }
}

Status VoiceOutput::Close() {
  if (closed_) return Status::Ok();
  closed_ = true;
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  device_.reset();
  if (!options_.stats_json.empty())
    MIMIC_RETURN_IF_ERROR(WriteFileAtomic(options_.stats_json, StatsToJson(stats())));
  std::lock_guard<std::mutex> lock(mu_);
  if (options_.output.empty() || IsAudioDeviceSpec(options_.output)) return Status::Ok();
  if (wav_.sample_rate == 0) wav_.sample_rate = 8000;  // nothing came: an empty file
  return WriteWav(options_.output, wav_);
}

std::string VoiceOutput::StatsToJson(const VoiceStats& s) {
  nlohmann::json j;
  j["mode"] = AudioModeName(s.mode);
  j["frames_played"] = s.counters.audio_frames_played;
  j["frames_concealed"] = s.counters.audio_frames_concealed;
  j["frames_late"] = s.counters.audio_frames_late;
  j["blocks_refused"] = s.counters.audio_blocks_refused;
  j["wav_start_us"] = s.wav_start_us;
  j["mouth_to_ear_p50_ms"] = s.offset_p50_us / 1000.0;
  j["mouth_to_ear_p95_ms"] = s.offset_p95_us / 1000.0;
  j["samples_written"] = s.samples_written;
  return j.dump(2) + "\n";
}

VoiceStats VoiceOutput::stats() const {
  std::lock_guard<std::mutex> lock(mu_);
  VoiceStats s = stats_;
  s.counters = playout_ ? Sum(finished_, playout_->counters()) : finished_;
  if (!offsets_.empty()) {
    std::vector<Micros> o = offsets_;
    std::sort(o.begin(), o.end());
    s.offset_p50_us = o[o.size() / 2];
    s.offset_p95_us = o[std::min(o.size() - 1, o.size() * 95 / 100)];
  }
  return s;
}

}  // namespace mimic
