// Uplink: mimic-send's network output — a SenderLink to the peer and the
// io thread that runs its socket, with session events logged as they
// happen, and the voice (voice_capture.h) when one is asked for. Created before calibration, so a
// bad peer or a busy port fails before minutes of it; Start() once streaming begins. Destroying it
// ends the session (Bye), gives the Bye a moment to leave, and stops and joins the thread.
//
// Thread-safety: create, start and destroy on one thread; the link is
// used as links.h says.
#pragma once

#include <memory>
#include <string>
#include <thread>

#include <boost/asio/io_context.hpp>

#include "common/transport/links.h"
#include "proto/mimic/profile.pb.h"
#include "sender/apps/voice_capture.h"

namespace mimic {

struct UplinkOptions {
  // HOST:PORT ("127.0.0.1:5004", "[::1]:5004", "localhost:5004";
  // common/transport/host_port.h): kInvalidArgument if malformed,
  // kNotFound if the name does not resolve.
  std::string peer;
  std::string key;    // pre-shared passphrase; empty: plain
  std::string name;   // shown to the receiver
  VoiceFlags voice;   // --audio-in etc.: the voice rides the same session
  bool loop = false;  // a WAV voice plays on repeat (with a looping video)
};

class Uplink {
 public:
  static StatusOr<std::unique_ptr<Uplink>> Create(const UplinkOptions& options, const Clock& clock);
  ~Uplink();

  // The person's appearance (a profile's), offered in the session and sent
  // once beside the stream (docs/wire-format.md); call before Start.
  // kInvalidArgument if it breaks the appearance's limits.
  Status OfferAppearance(const profile::Appearance& appearance);
  // Starts the session; logs where it streams (`frames_per_bundle` a packet).
  void Start(int64_t frames_per_bundle);
  SenderLink& link() { return *link_; }

 private:
  Uplink() = default;

  UplinkOptions options_;

  boost::asio::io_context io_;
  std::unique_ptr<SenderLink> link_;
  std::unique_ptr<VoiceCapture> voice_;
  std::thread thread_;
};

}  // namespace mimic
