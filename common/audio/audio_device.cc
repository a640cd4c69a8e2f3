#include "common/audio/audio_device.h"

#include <alsa/asoundlib.h>
#include <portaudio.h>

#include <fcntl.h>
#include <unistd.h>

#include <cstdarg>
#include <cstdio>
#include <mutex>

namespace mimic {
namespace {

void QuietAlsa(const char*, int, const char*, int, const char*, ...) {}

// Pa_Initialize once per process; it probes every host API, which on a
// machine without sound hardware makes ALSA print a screenful.
Status InitializeOnce() {
  static std::once_flag once;
  static PaError err = paNoError;
  std::call_once(once, [] {
    snd_lib_error_set_handler(QuietAlsa);
    // JACK's client library writes its failure to find a server straight
    // to stderr; the probe runs at start-up, before our other threads log.
    std::fflush(stderr);
    const int saved = dup(2);
    const int null = open("/dev/null", O_WRONLY);
    if (saved >= 0 && null >= 0) dup2(null, 2);
    err = Pa_Initialize();
    if (saved >= 0 && null >= 0) dup2(saved, 2);
    if (null >= 0) close(null);
    if (saved >= 0) close(saved);
  });
  if (err != paNoError) return Unavailable(std::string("PortAudio: ") + Pa_GetErrorText(err));
  return Status::Ok();
}

}  // namespace

bool IsAudioDeviceSpec(const std::string& spec) {
  return spec == "device" || spec.rfind("device:", 0) == 0;
}

StatusOr<std::unique_ptr<AudioDevice>> AudioDevice::Open(const std::string& spec, Direction dir,
                                                         int sample_rate, int frame_samples) {
  MIMIC_RETURN_IF_ERROR(InitializeOnce());
  const bool input = dir == Direction::kInput;
  const char* what = input ? "audio input" : "audio output";
  PaDeviceIndex index = input ? Pa_GetDefaultInputDevice() : Pa_GetDefaultOutputDevice();
  if (spec.size() > 7) {
    try {
      index = std::stoi(spec.substr(7));
    } catch (...) {
      return InvalidArgument("audio device '" + spec + "': want device or device:N");
    }
    if (index < 0 || index >= Pa_GetDeviceCount())
      return Unavailable(std::string("no ") + what + " device " + spec.substr(7) + " (" +
                         std::to_string(Pa_GetDeviceCount()) + " devices)");
  }
  if (index == paNoDevice) return Unavailable(std::string("no ") + what + " device found");
  const PaDeviceInfo* info = Pa_GetDeviceInfo(index);
  PaStreamParameters p{};
  p.device = index;
  p.channelCount = 1;
  p.sampleFormat = paInt16;
  p.suggestedLatency =
      info ? (input ? info->defaultLowInputLatency : info->defaultLowOutputLatency) : 0.05;
  PaStream* stream = nullptr;
  PaError err = Pa_OpenStream(&stream, input ? &p : nullptr, input ? nullptr : &p, sample_rate,
                              frame_samples, paClipOff, nullptr, nullptr);
  if (err == paNoError) err = Pa_StartStream(stream);
  if (err != paNoError) {
    if (stream) Pa_CloseStream(stream);
    return Unavailable(std::string(what) + " device " + (info ? info->name : "?") + ": " +
                       Pa_GetErrorText(err));
  }
  std::unique_ptr<AudioDevice> d(new AudioDevice());
  d->stream_ = stream;
  return d;
}

AudioDevice::~AudioDevice() {
  if (stream_) {
    Pa_StopStream(stream_);
    Pa_CloseStream(stream_);
  }
}

Status AudioDevice::Read(int16_t* pcm, size_t n) {
  const PaError err = Pa_ReadStream(stream_, pcm, static_cast<unsigned long>(n));
  if (err != paNoError && err != paInputOverflowed)
    return IoError(std::string("audio input: ") + Pa_GetErrorText(err));
  return Status::Ok();
}

Status AudioDevice::Write(const int16_t* pcm, size_t n) {
  const PaError err = Pa_WriteStream(stream_, pcm, static_cast<unsigned long>(n));
  if (err != paNoError && err != paOutputUnderflowed)
    return IoError(std::string("audio output: ") + Pa_GetErrorText(err));
  return Status::Ok();
}

}  // namespace mimic
