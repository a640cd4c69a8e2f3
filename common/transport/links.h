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
//   (*link)->snapshot();              // state, counters, peer's report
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

// What both links share: the endpoint, the 20 ms timer, Stop, and the rule
// that every io-thread handler ends with Flush: send the session's outbox,
// hand its events to the app, publish a snapshot. The session itself and
// its snapshot live in the derived link, reached through the hooks below
// (all called on the io thread).
class SessionLink {
 public:
  virtual ~SessionLink();
  SessionLink(const SessionLink&) = delete;
  SessionLink& operator=(const SessionLink&) = delete;

  // Says Bye (if a session is open) and stops the timer; safe from any thread.
  void Stop(const std::string& reason);

 protected:
  SessionLink(boost::asio::io_context& io, std::unique_ptr<UdpEndpoint> endpoint,
              const Clock& clock);

  // The session's timers now, then again every kLinkTickUs until Stop.
  void Tick();
  void Flush(Outbox& out);

  // Runs Tick at `due` if that is before the timer's next expiry.
  void ArmTimer(Micros due);

  virtual void BeforeTick() {}
  // A session deadline finer than the tick (INT64_MAX: none).
  virtual Micros SessionDeadline() const { return INT64_MAX; }
  virtual void SessionTimer(Micros now, Outbox* out) = 0;
  virtual void SessionClose(const std::string& reason, Micros now, Outbox* out) = 0;
  virtual std::vector<SessionEvent> TakeSessionEvents() = 0;
  virtual void HandleEvent(const SessionEvent& event, Micros now) = 0;
  virtual void Publish() = 0;  // under mu_

  boost::asio::io_context& io_;
  std::unique_ptr<UdpEndpoint> endpoint_;
  const Clock& clock_;
  bool stopped_ = false;   // io thread only
  mutable std::mutex mu_;  // guards the derived link's snapshot

 private:
  boost::asio::steady_timer timer_;
  Micros timer_due_ = INT64_MAX;  // io thread only
};

struct SenderLinkOptions {
  std::string bind_host = "0.0.0.0";  // "::" for IPv6
  uint16_t bind_port = 0;             // 0 = ephemeral
  PeerAddress receiver;
  SessionConfig session;
};

class SenderLink final : public SessionLink {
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
    PeerAddress receiver;
    std::string key_mismatch;                 // SenderSession::key_mismatch()
    AudioMode audio_mode = AudioMode::kNone;  // granted this session
    // Audio pushed while no audio was granted (or no session was open).
    uint64_t audio_blocks_dropped = 0;
    SenderSession::AppearanceState appearance = SenderSession::AppearanceState::kNone;
  };
  using EventHandler = std::function<void(const SessionEvent&)>;

  static StatusOr<std::unique_ptr<SenderLink>> Create(boost::asio::io_context& io,
                                                      SenderLinkOptions options,
                                                      const Clock& clock);
  ~SenderLink() override;

  // Set before Start; called on the io thread for every session event.
  void set_event_handler(EventHandler handler) { on_event_ = std::move(handler); }
  // The appearance to offer (SenderSession::SetAppearance); call before
  // Start. kInvalidArgument if empty or over kMaxBlobBytes.
  Status SetAppearance(std::vector<uint8_t> bytes);
  void Start();
  void PushBundle(EncodedBundle bundle);
  // Voice: coded speech frames (SenderSession::SendAudio); safe from any
  // thread, like PushBundle.
  void PushAudio(EncodedAudio audio);
  Snapshot snapshot() const;

 private:
  SenderLink(boost::asio::io_context& io, std::unique_ptr<UdpEndpoint> endpoint,
             SenderLinkOptions options, const Clock& clock);
  void SessionTimer(Micros now, Outbox* out) override { session_.OnTimer(now, out); }
  Micros SessionDeadline() const override { return session_.next_repeat_us(); }
  void SessionClose(const std::string& reason, Micros now, Outbox* out) override {
    session_.Close(reason, now, out);
  }
  std::vector<SessionEvent> TakeSessionEvents() override { return session_.TakeEvents(); }
  void HandleEvent(const SessionEvent& event, Micros) override {
    if (on_event_) on_event_(event);
  }
  void Publish() override;

  SenderSession session_;
  EventHandler on_event_;
  uint64_t dropped_ = 0;
  uint64_t audio_dropped_ = 0;
  Snapshot snapshot_;  // guarded by mu_
};

struct ReceiverLinkOptions {
  std::string bind_host = "0.0.0.0";
  uint16_t bind_port = 5004;
  SessionConfig session;
};

class ReceiverLink final : public SessionLink {
 public:
  struct Snapshot {
    ReceiverSession::State state = ReceiverSession::State::kListening;
    uint64_t session_id = 0;
    PeerAddress peer;
    std::string peer_name;
    Counters counters;  // transport part (datagrams, rejected by reason)
    PeerAddress local;
    AudioMode audio_mode = AudioMode::kNone;  // granted to the sender
    // This session's channel loss before repair (ChannelLossMeter).
    uint64_t channel_frames = 0;
    uint64_t channel_frames_lost = 0;
  };
  // `arrival_us` is the link clock's time when the datagram was read.
  using BundleHandler = std::function<void(EncodedBundle&& bundle, Micros arrival_us)>;
  using EventHandler = std::function<void(const SessionEvent& event, Micros now)>;
  // Voice: each audio block of the session, in the granted mode. Without
  // a handler, audio is refused (counted) and the face used alone.
  using AudioHandler = std::function<void(EncodedAudio&& audio, AudioMode mode, Micros arrival_us)>;
  // The sender's appearance, once complete or found in the cache
  // (ReceiverSession::TakeAppearance), on the io thread.
  using AppearanceHandler = std::function<void(ReceivedAppearance&& appearance)>;

  static StatusOr<std::unique_ptr<ReceiverLink>> Create(boost::asio::io_context& io,
                                                        ReceiverLinkOptions options,
                                                        const Clock& clock);
  ~ReceiverLink() override;

  // Set both before Start.
  void set_bundle_handler(BundleHandler h) { on_bundle_ = std::move(h); }
  void set_event_handler(EventHandler h) { on_event_ = std::move(h); }
  void set_audio_handler(AudioHandler h) { on_audio_ = std::move(h); }
  void set_appearance_handler(AppearanceHandler h) { on_appearance_ = std::move(h); }
  void Start();
  // The playout's counters, reported to the sender in keepalives.
  void SetPlayoutCounters(const Counters& playout);
  Snapshot snapshot() const;

 private:
  ReceiverLink(boost::asio::io_context& io, std::unique_ptr<UdpEndpoint> endpoint,
               ReceiverLinkOptions options, const Clock& clock);
  // The playout's latest counters go into the session's next keepalive.
  void BeforeTick() override;
  void SessionTimer(Micros now, Outbox* out) override { session_.OnTimer(now, out); }
  void SessionClose(const std::string& reason, Micros, Outbox* out) override {
    session_.Close(reason, out);
  }
  std::vector<SessionEvent> TakeSessionEvents() override { return session_.TakeEvents(); }
  void HandleEvent(const SessionEvent& event, Micros now) override {
    if (on_event_) on_event_(event, now);
  }
  void Publish() override;

  ReceiverSession session_;
  BundleHandler on_bundle_;
  EventHandler on_event_;
  AudioHandler on_audio_;
  AppearanceHandler on_appearance_;
  Snapshot snapshot_;         // guarded by mu_
  Counters playout_pending_;  // guarded by mu_
};

}  // namespace mimic
