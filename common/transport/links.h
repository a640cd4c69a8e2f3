// SenderLink and ReceiverLink: a session state machine, its UdpEndpoint and
// a 20 ms timer, glued together on the app's io_context. This is the API an
// app uses; the state machines themselves are sender_session.h and
// receiver_session.h.
//
//   boost::asio::io_context io;
//   auto link = SenderLink::Create(io, {"0.0.0.0", 0, receiver_addr, config},
//                                  SteadyClock::Get());
//   (*link)->Start();                 std::thread io_thread([&] { io.run(); });
//   (*link)->PushBundle(bundle);      // from the capture thread
//   (*link)->Snapshot();              // state, counters, peer's report
//   (*link)->Stop("bye"); io.stop(); io_thread.join();
//
// The receiver side hands each valid bundle and each session event to
// callbacks on the io thread (they must not block: push into the playout,
// which takes a short lock, and return).
//
// Thread-safety: Start, Stop, PushBundle and Snapshot are safe from any
// thread (they post to the io thread or take a mutex). Callbacks run on the
// io thread. Destroy a link only after its io_context has stopped running.
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>

#include "common/base/clock.h"
#include "common/codec/codec_types.h"
#include "common/transport/counters.h"
#include "common/transport/receiver_session.h"
#include "common/transport/sender_session.h"
#include "common/transport/udp_endpoint.h"

namespace mimic {

inline constexpr Micros kLinkTickUs = 20'000;

struct SenderLinkOptions {
  std::string bind_host = "0.0.0.0";  // "::" for IPv6
  uint16_t bind_port = 0;             // 0 = ephemeral
  PeerAddress receiver;
  SessionConfig session;
};

class SenderLink {
 public:
  struct Snapshot {
    SenderSession::State state = SenderSession::State::kIdle;
    uint64_t session_id = 0;
    uint64_t session_generation = 0;
    Counters counters;
    wire::Keepalive peer_report;  // the receiver's counters, as last reported
    Micros rtt_us = -1;
    // Pushed while no session was open, or P bundles of a new session
    // before its first intra bundle (SenderSession::SendBundle).
    uint64_t bundles_dropped = 0;
    PeerAddress local;
  };
  using EventHandler = std::function<void(const SessionEvent&)>;

  static StatusOr<std::unique_ptr<SenderLink>> Create(boost::asio::io_context& io,
                                                      SenderLinkOptions options,
                                                      const Clock& clock);
  ~SenderLink();

  // Set before Start; called on the io thread for every session event.
  void set_event_handler(EventHandler handler) { on_event_ = std::move(handler); }
  void Start();
  void PushBundle(EncodedBundle bundle);
  void Stop(const std::string& reason);
  Snapshot snapshot() const;

 private:
  SenderLink(boost::asio::io_context& io, std::unique_ptr<UdpEndpoint> endpoint,
             SenderLinkOptions options, const Clock& clock);
  void Tick();
  void Flush(Outbox& out);
  void Publish();

  boost::asio::io_context& io_;
  std::unique_ptr<UdpEndpoint> endpoint_;
  const Clock& clock_;
  SenderSession session_;
  boost::asio::steady_timer timer_;
  EventHandler on_event_;
  uint64_t dropped_ = 0;
  bool stopped_ = false;
  mutable std::mutex mu_;
  Snapshot snapshot_;  // guarded by mu_
};

struct ReceiverLinkOptions {
  std::string bind_host = "0.0.0.0";
  uint16_t bind_port = 5004;
  SessionConfig session;
};

class ReceiverLink {
 public:
  struct Snapshot {
    ReceiverSession::State state = ReceiverSession::State::kListening;
    uint64_t session_id = 0;
    PeerAddress peer;
    std::string peer_name;
    Counters counters;  // transport part (datagrams, rejected by reason)
    PeerAddress local;
  };
  // `arrival_us` is the link clock's time when the datagram was read.
  using BundleHandler = std::function<void(EncodedBundle&& bundle, Micros arrival_us)>;
  using EventHandler = std::function<void(const SessionEvent& event, Micros now)>;

  static StatusOr<std::unique_ptr<ReceiverLink>> Create(boost::asio::io_context& io,
                                                        ReceiverLinkOptions options,
                                                        const Clock& clock);
  ~ReceiverLink();

  // Set both before Start.
  void set_bundle_handler(BundleHandler h) { on_bundle_ = std::move(h); }
  void set_event_handler(EventHandler h) { on_event_ = std::move(h); }
  void Start();
  void Stop(const std::string& reason);
  // The playout's counters, reported to the sender in keepalives.
  void SetPlayoutCounters(const Counters& playout);
  Snapshot snapshot() const;

 private:
  ReceiverLink(boost::asio::io_context& io, std::unique_ptr<UdpEndpoint> endpoint,
               ReceiverLinkOptions options, const Clock& clock);
  void Tick();
  void Flush(Outbox& out);
  void Publish();

  boost::asio::io_context& io_;
  std::unique_ptr<UdpEndpoint> endpoint_;
  const Clock& clock_;
  ReceiverSession session_;
  boost::asio::steady_timer timer_;
  BundleHandler on_bundle_;
  EventHandler on_event_;
  bool stopped_ = false;
  mutable std::mutex mu_;
  Snapshot snapshot_;         // guarded by mu_
  Counters playout_pending_;  // guarded by mu_
};

}  // namespace mimic
