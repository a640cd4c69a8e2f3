// AudioDevice: the sound card through PortAudio, blocking reads and writes
// of 16-bit mono at a mode's rate. Only the apps' audio threads use it
// (threads and devices live at the edges).
//
// "device" is the default device, "device:N" PortAudio's device N. A
// missing or busy device is kUnavailable with one clear message (the app
// logs it and the call goes on without audio). ALSA's own complaints on a
// machine without a sound card are silenced: the one line is ours.
//
// Thread-safety: one thread per device; Open/close from any one thread.
#pragma once

#include <memory>
#include <string>

#include "common/base/status.h"

namespace mimic {

// True for "device" and "device:N" (what --audio-in/--audio-out take
// besides a WAV path).
bool IsAudioDeviceSpec(const std::string& spec);

class AudioDevice {
 public:
  enum class Direction { kInput, kOutput };
  static StatusOr<std::unique_ptr<AudioDevice>> Open(const std::string& spec, Direction dir,
                                                     int sample_rate, int frame_samples);
  ~AudioDevice();
  AudioDevice(const AudioDevice&) = delete;
  AudioDevice& operator=(const AudioDevice&) = delete;

  // Blocks until `n` samples were captured / accepted. kIoError on failure
  // (an overflow or underrun is not a failure: the samples are still good).
  Status Read(int16_t* pcm, size_t n);
  Status Write(const int16_t* pcm, size_t n);

 private:
  AudioDevice() = default;
  void* stream_ = nullptr;  // PaStream
};

}  // namespace mimic
