// VoiceOutput: mimic-recv's voice — the session's audio blocks into an
// AudioPlayout, and its samples, on the playout clock, out to a WAV file
// (written at Close, atomically) or a sound card (AudioDevice), from a
// thread of its own that pulls every 10 ms. The WAV is a timeline: a
// silence while no audio plays is written as silence, so its sample k was
// played at wav_start_us + k / rate.
//
// Thread-safety: OnAudio and OnSessionEvent from the io thread; offset_us
// from any thread; Close and stats from the thread that opened it.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "common/audio/audio_device.h"
#include "common/audio/wav_file.h"
#include "common/base/clock.h"
#include "common/transport/session_types.h"
#include "receiver/playout/audio_playout.h"

namespace mimic {

struct VoiceOutputOptions {
  std::string output;      // a WAV path, "device" or "device:N"
  std::string stats_json;  // VoiceStats written here at Close ("" = none)
  AudioPlayoutConfig playout;
};

struct VoiceStats {
  AudioMode mode = AudioMode::kNone;
  Counters counters;          // audio_frames_played / concealed / late, blocks refused
  Micros wav_start_us = -1;   // play time of the WAV's first sample (-1: none)
  // Play time − capture time of each frame (mouth to ear, before the
  // sound card's own latency), in microseconds.
  Micros offset_p50_us = 0, offset_p95_us = 0;
  uint64_t samples_written = 0;
};

// mimic-recv's voice flags: --audio-out, --audio-jitter-ms, --no-audio,
// --audio-stats.
struct VoiceOutputFlags {
  std::string output, stats_json;
  int64_t jitter_ms = 40;
  bool no_audio = false;
};
class Flags;
void AddVoiceOutputFlags(Flags* flags, VoiceOutputFlags* voice);

class VoiceOutput;
// The output the flags ask for, or null (no --audio-out, --no-audio, or a
// device that cannot be opened: one warning line, and no audio is granted).
StatusOr<std::unique_ptr<VoiceOutput>> OpenVoiceOutput(const VoiceOutputFlags& flags,
                                                       const Clock& clock);

class VoiceOutput {
 public:
  // A device that cannot be opened is kUnavailable (the caller goes on
  // without voice).
  static StatusOr<std::unique_ptr<VoiceOutput>> Open(const VoiceOutputOptions& options,
                                                     const Clock& clock);
  ~VoiceOutput();

  void OnAudio(EncodedAudio&& audio, AudioMode mode, Micros arrival_us);
  void OnSessionEvent(const SessionEvent& event);
  // The offset the face needs to meet the audio (AudioPlayout::
  // face_offset_us) while it plays; 0 before.
  Micros offset_us() const { return offset_.load(); }
  // Stops the thread; writes the WAV.
  Status Close();
  VoiceStats stats() const;
  bool writes_wav() const { return !options_.output.empty() && !IsAudioDeviceSpec(options_.output); }
  const std::string& wav_path() const { return options_.output; }
  static std::string StatsToJson(const VoiceStats& stats);

 private:
  VoiceOutput(const VoiceOutputOptions& options, const Clock& clock) : options_(options), clock_(clock) {}
  void Run();
  void Emit(const std::vector<int16_t>& pcm, Micros first_play_us);

  VoiceOutputOptions options_;
  const Clock& clock_;
  mutable std::mutex mu_;  // guards playout_, stats_ and the WAV buffer
  std::unique_ptr<AudioPlayout> playout_;
  Counters finished_;  // counters of earlier sessions' playouts
  VoiceStats stats_;
  PcmAudio wav_;
  std::vector<Micros> offsets_;
  std::unique_ptr<AudioDevice> device_;
  bool device_failed_ = false;
  std::atomic<Micros> offset_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
  bool closed_ = false;
};

}  // namespace mimic
