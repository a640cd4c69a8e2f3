// VoiceCapture: mimic-send's voice — samples from a WAV file (paced in real
// time, like a microphone) or a sound card (AudioDevice), coded by a
// VoiceEncoder and pushed to the SenderLink on a thread of its own.
// Capture times are the link clock's, the clock the face frames carry, so
// the receiver can play both in sync. Created before streaming (a bad WAV
// fails first, with one line); Start() when streaming begins. Destroying
// it stops and joins the thread.
//
// Thread-safety: create, start and destroy on one thread.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <thread>

#include "common/audio/audio_device.h"
#include "common/audio/voice_encoder.h"
#include "common/audio/wav_file.h"
#include "common/base/clock.h"
#include "common/transport/links.h"

namespace mimic {

struct VoiceCaptureOptions {
  std::string input;  // a WAV path, "device" or "device:N"
  AudioMode mode = AudioMode::kCodec2_1300;
  int opus_bps = 12000;
  bool loop = false;  // a WAV plays on repeat
};

// mimic-send's voice flags: --audio-in, --audio-mode, --opus-bitrate,
// --no-audio.
struct VoiceFlags {
  std::string input, mode = "1300";
  int64_t opus_bps = 12000;
  bool no_audio = false;
};
class Flags;
void AddVoiceFlags(Flags* flags, VoiceFlags* voice);

class VoiceCapture;
// The capture the flags ask for, or null for none (no --audio-in, or
// --no-audio). A device that cannot be opened is logged as one warning
// line and gives null: the call goes on without voice. A bad mode or WAV
// is an error.
StatusOr<std::unique_ptr<VoiceCapture>> OpenVoiceCapture(const VoiceFlags& flags, bool loop,
                                                         const Clock& clock);

class VoiceCapture {
 public:
  // A WAV that cannot be read, or whose rate is not the mode's, is an
  // error (kCorrupt / kInvalidArgument). A device that cannot be opened is
  // kUnavailable: the caller goes on without voice.
  static StatusOr<std::unique_ptr<VoiceCapture>> Open(const VoiceCaptureOptions& options,
                                                      const Clock& clock);
  ~VoiceCapture();

  void Start(SenderLink* link);
  AudioMode mode() const { return options_.mode; }
  uint64_t frames_encoded() const { return frames_.load(); }

 private:
  VoiceCapture(const VoiceCaptureOptions& options, const Clock& clock) : options_(options), clock_(clock) {}
  void RunWav(SenderLink* link);
  void RunDevice(SenderLink* link);
  void Send(SenderLink* link, const int16_t* pcm, size_t n, Micros capture_us);

  VoiceCaptureOptions options_;
  const Clock& clock_;
  std::unique_ptr<VoiceEncoder> encoder_;
  PcmAudio wav_;
  std::unique_ptr<AudioDevice> device_;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> frames_{0};
  std::thread thread_;
};

}  // namespace mimic
