#include "common/audio/audio_device.h"

#include <alsa/asoundlib.h>
#include <portaudio.h>

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <condition_variable>
#include <cstdarg>
#include <cstdio>
#include <memory>
#include <mutex>
#include <thread>

namespace mimic {
namespace {

void QuietAlsa(const char*, int, const char*, int, const char*, ...) {}

// Pa_Initialize once per process; it probes every host API, which on a
// machine without sound hardware makes ALSA print a screenful. Runs on an
// open's worker thread (below).
PaError InitializeOnce() {
  static std::once_flag once;
  static PaError err = paNoError;
  std::call_once(once, [] {
    snd_lib_error_set_handler(QuietAlsa);
    err = Pa_Initialize();
  });
  return err;
}

// The state shared by the opening thread and its worker. Deliberately
// leaked: an abandoned worker may still be inside PortAudio when the
// process exits, and must find its mutex alive if it wakes up then.
struct OpenState {
  std::mutex mu;
  std::condition_variable cv;
  bool busy = false;       // a worker is inside PortAudio
  bool abandoned = false;  // ... and its opener stopped waiting for it
};
OpenState& State() {
  static OpenState* s = new OpenState();
  return *s;
}

// A torn JACK registry (a region file whose sibling was never sized) is
// mapped past its end, and the first touch is a SIGBUS inside libjack.
// On an open's worker that parks the worker for good, so the opener's
// deadline reports it like any hang; on any other thread the previous
// action is put back and the faulting access runs again under it.
thread_local bool t_open_worker = false;
struct sigaction g_previous_bus;

void OnBus(int, siginfo_t*, void*) {
  if (t_open_worker) {
    for (;;) pause();
  }
  sigaction(SIGBUS, &g_previous_bus, nullptr);
}

void GuardBusOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    struct sigaction a {};
    a.sa_sigaction = OnBus;
    a.sa_flags = SA_SIGINFO;
    sigemptyset(&a.sa_mask);
    sigaction(SIGBUS, &a, &g_previous_bus);
  });
}

struct OpenJob {
  bool done = false;
  PaError err = paNoError;
  std::string error;  // a message of ours (no such device), else err's text
  std::string name;   // the device's name
  PaStream* stream = nullptr;
};

// Runs on the worker: everything that touches PortAudio.
void OpenOnWorker(OpenJob* job, int index, bool input, int sample_rate, int frame_samples) {
  const char* what = input ? "audio input" : "audio output";
  if ((job->err = InitializeOnce()) != paNoError) {
    job->error = std::string("PortAudio: ") + Pa_GetErrorText(job->err);
    return;
  }
  if (index < 0) {
    index = input ? Pa_GetDefaultInputDevice() : Pa_GetDefaultOutputDevice();
    if (index == paNoDevice) {
      job->error = std::string("no ") + what + " device found";
      return;
    }
  } else if (index >= Pa_GetDeviceCount()) {
    job->error = std::string("no ") + what + " device " + std::to_string(index) + " (" +
                 std::to_string(Pa_GetDeviceCount()) + " devices)";
    return;
  }
  const PaDeviceInfo* info = Pa_GetDeviceInfo(index);
  job->name = info ? info->name : "?";
  PaStreamParameters p{};
  p.device = index;
  p.channelCount = 1;
  p.sampleFormat = paInt16;
  p.suggestedLatency =
      info ? (input ? info->defaultLowInputLatency : info->defaultLowOutputLatency) : 0.05;
  PaError err = Pa_OpenStream(&job->stream, input ? &p : nullptr, input ? nullptr : &p,
                              sample_rate, frame_samples, paClipOff, nullptr, nullptr);
  if (err == paNoError) err = Pa_StartStream(job->stream);
  if (err != paNoError) {
    if (job->stream) Pa_CloseStream(job->stream);
    job->stream = nullptr;
    job->error = std::string(what) + " device " + job->name + ": " + Pa_GetErrorText(err);
  }
}

// stderr to /dev/null while it lives: JACK's client library writes its
// failure to find a server straight to fd 2 during Pa_Initialize. Restored
// by the opener when it stops waiting, whether or not the worker is done.
class QuietStderr {
 public:
  QuietStderr() {
    std::fflush(stderr);
    saved_ = dup(2);
    const int null = open("/dev/null", O_WRONLY);
    if (saved_ >= 0 && null >= 0) dup2(null, 2);
    if (null >= 0) close(null);
  }
  ~QuietStderr() {
    if (saved_ < 0) return;
    dup2(saved_, 2);
    close(saved_);
  }

 private:
  int saved_ = -1;
};

}  // namespace

bool IsAudioDeviceSpec(const std::string& spec) {
  return spec == "device" || spec.rfind("device:", 0) == 0;
}

StatusOr<std::unique_ptr<AudioDevice>> AudioDevice::Open(const std::string& spec, Direction dir,
                                                         int sample_rate, int frame_samples) {
  const bool input = dir == Direction::kInput;
  const char* what = input ? "audio input" : "audio output";
  int index = -1;  // the default device
  if (spec.size() > 7) {
    try {
      index = std::stoi(spec.substr(7));
    } catch (...) {
      index = -2;
    }
    if (index < 0) return InvalidArgument("audio device '" + spec + "': want device or device:N");
  }
  const std::string stuck = std::string(what) + ": the sound device did not open within " +
                            std::to_string(kOpenDeadlineMs / 1000) +
                            " s (is another program holding it?)";
  OpenState& st = State();
  std::unique_lock<std::mutex> lock(st.mu);
  // One worker in PortAudio at a time (it is not thread-safe); one stuck
  // there means the next open would only queue behind it.
  if (st.abandoned) return Unavailable(stuck);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(kOpenDeadlineMs);
  if (!st.cv.wait_until(lock, deadline, [&] { return !st.busy; })) return Unavailable(stuck);
  st.busy = true;
  // The worker owns the job once it is abandoned; shared until then.
  auto job = std::make_shared<OpenJob>();
  std::unique_ptr<QuietStderr> quiet;
  static bool initialized = false;  // guarded by st.mu
  if (!initialized) quiet = std::make_unique<QuietStderr>();
  GuardBusOnce();
  std::thread([job, index, input, sample_rate, frame_samples] {
    t_open_worker = true;
    OpenOnWorker(job.get(), index, input, sample_rate, frame_samples);
    t_open_worker = false;
    OpenState& st = State();
    std::lock_guard<std::mutex> lock(st.mu);
    if (st.abandoned && job->stream) {  // too late: nobody will play it
      Pa_StopStream(job->stream);
      Pa_CloseStream(job->stream);
      job->stream = nullptr;
    }
    job->done = true;
    st.busy = false;
    st.abandoned = false;
    st.cv.notify_all();
  }).detach();
  const bool done = st.cv.wait_until(lock, deadline, [&] { return job->done; });
  quiet.reset();
  if (!done) {
    st.abandoned = true;
    return Unavailable(stuck);
  }
  initialized = true;
  if (!job->stream) return Unavailable(job->error);
  std::unique_ptr<AudioDevice> d(new AudioDevice());
  d->stream_ = job->stream;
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
