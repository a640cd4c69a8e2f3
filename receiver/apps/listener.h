// Listener: mimic-recv's network input — a NetworkSource and the io thread
// that runs its socket, and the voice output its audio goes to. Destroying it says Bye to the peer, gives the Bye a
// moment to leave, and stops and joins the thread.
//
// Thread-safety: create and destroy on one thread; the source is used as
// NetworkSource says.
#pragma once

#include <memory>
#include <thread>

#include <boost/asio/io_context.hpp>

#include "receiver/apps/voice_output.h"
#include "receiver/pipeline/network_source.h"

namespace mimic {

class Listener {
 public:
  // With `voice`, the session's audio plays through it and the face is
  // held back to the audio's playout offset (one clock, face meets sound).
  static StatusOr<std::unique_ptr<Listener>> Start(NetworkSourceOptions options,
                                                   const Clock& clock,
                                                   const VoiceOutputFlags& voice = {});
  // Says Bye, stops the io thread and finishes the voice (its WAV and
  // stats files); the destructor does the same, ignoring errors.
  Status Close();
  // After Close: the voice WAV (if --audio-out was a file and speech came)
  // as the sound track of `video` (empty: nothing), whose slot 0 was at
  // `video_start_us` on the clock.
  Status MuxVoiceInto(const std::string& video, Micros video_start_us);
  ~Listener();

  NetworkSource& source() { return *source_; }

 private:
  Listener() = default;

  boost::asio::io_context io_;
  std::unique_ptr<NetworkSource> source_;
  std::unique_ptr<VoiceOutput> voice_;
  std::thread thread_;
};

}  // namespace mimic
