// AudioDevice: the sound card through PortAudio, blocking reads and writes
// of 16-bit mono at a mode's rate. Only the apps' audio threads use it
// (threads and devices live at the edges).
//
// "device" is the default device, "device:N" PortAudio's device N. A
// missing or busy device is kUnavailable with one clear message (the app
// logs it and the call goes on without audio). ALSA's own complaints on a
// machine without a sound card are silenced: the one line is ours.
//
// Opening never hangs the caller: PortAudio probes every host API it was
// built with (Debian's: ALSA, OSS and JACK), and JACK's client library
// waits, silently and for as long as it takes, on a shared-memory registry
// (/dev/shm/jack_db-UID) that a killed process left half made or locked.
// PortAudio has no way to leave a host API out at run time, so Open runs
// Pa_Initialize and Pa_OpenStream on a worker thread and waits at most
// kOpenDeadlineMs; past it the open is kUnavailable ("the sound device did
// not open within 3 s ...") and the worker is abandoned, detached: it keeps
// the process neither alive nor from exiting, closes whatever it opens
// late, and until it comes back every further Open fails at once with the
// same message. A SIGBUS on the worker (JACK mapping a torn registry past
// its end) parks the worker instead of killing the process, and counts as
// a hang; the handler stays installed and leaves other threads' faults to
// the previous action. (While the first open waits, stderr goes to
// /dev/null.)
//
// Thread-safety: one thread per device; Open from any thread (opens are
// serialised).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "common/base/status.h"

namespace mimic {

// True for "device" and "device:N" (what --audio-in/--audio-out take
// besides a WAV path).
bool IsAudioDeviceSpec(const std::string& spec);

class AudioDevice {
 public:
  static constexpr int kOpenDeadlineMs = 3000;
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
