#include "common/transport/links.h"

#include <algorithm>
#include <chrono>

#include <boost/asio/post.hpp>

namespace mimic {

namespace asio = boost::asio;

// ---- SessionLink ----

SessionLink::SessionLink(asio::io_context& io, std::unique_ptr<UdpEndpoint> endpoint,
                         const Clock& clock)
    : io_(io), endpoint_(std::move(endpoint)), clock_(clock), timer_(io) {}

SessionLink::~SessionLink() = default;

void SessionLink::Tick() {
  if (stopped_) return;
  timer_due_ = INT64_MAX;
  BeforeTick();
  Outbox out;
  SessionTimer(clock_.NowMicros(), &out);
  Flush(out);
  ArmTimer(clock_.NowMicros() + kLinkTickUs);
}

void SessionLink::ArmTimer(Micros due) {
  if (stopped_ || due >= timer_due_) return;
  timer_due_ = due;
  // Re-arming cancels the wait before (its handler sees operation_aborted).
  timer_.expires_after(std::chrono::microseconds(std::max<Micros>(0, due - clock_.NowMicros())));
  timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec) Tick();
  });
}

void SessionLink::Stop(const std::string& reason) {
  asio::post(io_, [this, reason] {
    if (stopped_) return;
    Outbox out;
    SessionClose(reason, clock_.NowMicros(), &out);
    Flush(out);
    stopped_ = true;
    timer_.cancel();
  });
}

void SessionLink::Flush(Outbox& out) {
  for (auto& o : out) endpoint_->Send(o.to, std::move(o.bytes));
  out.clear();
  const Micros now = clock_.NowMicros();
  for (const auto& e : TakeSessionEvents()) HandleEvent(e, now);
  {
    std::lock_guard<std::mutex> lock(mu_);
    Publish();
  }
  ArmTimer(SessionDeadline());
}

// ---- SenderLink ----

StatusOr<std::unique_ptr<SenderLink>> SenderLink::Create(asio::io_context& io,
                                                         SenderLinkOptions options,
                                                         const Clock& clock) {
  MIMIC_ASSIGN_OR_RETURN(auto endpoint,
                         UdpEndpoint::Bind(io, options.bind_host, options.bind_port));
  if (endpoint->local().is_v6 != options.receiver.is_v6 && !options.receiver.is_v6) {
    // An IPv6 socket can reach IPv4 peers only when bound to "::".
  } else if (!endpoint->local().is_v6 && options.receiver.is_v6) {
    return InvalidArgument("receiver " + options.receiver.ToString() +
                           " is IPv6 but the sender socket is IPv4 (bind \"::\")");
  }
  return std::unique_ptr<SenderLink>(
      new SenderLink(io, std::move(endpoint), std::move(options), clock));
}

SenderLink::SenderLink(asio::io_context& io, std::unique_ptr<UdpEndpoint> endpoint,
                       SenderLinkOptions options, const Clock& clock)
    : SessionLink(io, std::move(endpoint), clock),
      session_(std::move(options.session), options.receiver) {
  snapshot_.local = endpoint_->local();
}

SenderLink::~SenderLink() = default;

void SenderLink::Start() {
  asio::post(io_, [this] {
    endpoint_->StartReceiving([this](const PeerAddress& from, std::string_view bytes) {
      Outbox out;
      session_.OnDatagram(from, bytes, clock_.NowMicros(), &out);
      Flush(out);
    });
    Outbox out;
    session_.Start(clock_.NowMicros(), &out);
    Flush(out);
    Tick();
  });
}

Status SenderLink::SetAppearance(std::vector<uint8_t> bytes) {
  // Before Start, so it runs before the first Hello (posted in order).
  MIMIC_ASSIGN_OR_RETURN(BlobSender check, BlobSender::Create(bytes));
  (void)check;
  asio::post(
      io_, [this, b = std::move(bytes)]() mutable { (void)session_.SetAppearance(std::move(b)); });
  return Status::Ok();
}

void SenderLink::PushBundle(EncodedBundle bundle) {
  asio::post(io_, [this, b = std::move(bundle)] {
    if (stopped_) return;
    Outbox out;
    if (!session_.SendBundle(b, clock_.NowMicros(), &out)) ++dropped_;
    Flush(out);
  });
}

void SenderLink::PushAudio(EncodedAudio audio) {
  asio::post(io_, [this, a = std::move(audio)] {
    if (stopped_) return;
    Outbox out;
    if (!session_.SendAudio(a, clock_.NowMicros(), &out)) ++audio_dropped_;
    Flush(out);
  });
}

void SenderLink::Publish() {
  snapshot_.audio_mode = session_.audio_mode();
  snapshot_.audio_blocks_dropped = audio_dropped_;
  snapshot_.state = session_.state();
  snapshot_.session_id = session_.session_id();
  snapshot_.session_generation = session_.session_generation();
  snapshot_.counters = session_.counters();
  snapshot_.peer_report = session_.peer_report();
  snapshot_.rtt_us = session_.rtt_us();
  snapshot_.bundles_dropped = dropped_;
  snapshot_.receiver = session_.receiver();
  snapshot_.key_mismatch = session_.key_mismatch();
  snapshot_.appearance = session_.appearance_state();
}

SenderLink::Snapshot SenderLink::snapshot() const {
  std::lock_guard<std::mutex> lock(mu_);
  return snapshot_;
}

// ---- ReceiverLink ----

StatusOr<std::unique_ptr<ReceiverLink>> ReceiverLink::Create(asio::io_context& io,
                                                             ReceiverLinkOptions options,
                                                             const Clock& clock) {
  MIMIC_ASSIGN_OR_RETURN(auto endpoint,
                         UdpEndpoint::Bind(io, options.bind_host, options.bind_port));
  return std::unique_ptr<ReceiverLink>(
      new ReceiverLink(io, std::move(endpoint), std::move(options), clock));
}

ReceiverLink::ReceiverLink(asio::io_context& io, std::unique_ptr<UdpEndpoint> endpoint,
                           ReceiverLinkOptions options, const Clock& clock)
    : SessionLink(io, std::move(endpoint), clock), session_(std::move(options.session)) {
  snapshot_.local = endpoint_->local();
}

ReceiverLink::~ReceiverLink() = default;

void ReceiverLink::Start() {
  asio::post(io_, [this] {
    endpoint_->StartReceiving([this](const PeerAddress& from, std::string_view bytes) {
      if (stopped_) return;
      const Micros now = clock_.NowMicros();
      Outbox out;
      std::vector<EncodedBundle> bundles;
      std::vector<EncodedAudio> audio;
      session_.OnDatagram(from, bytes, now, &out, &bundles, on_audio_ ? &audio : nullptr);
      // Events first: a new session must reset the playout before its
      // first bundle arrives.
      Flush(out);
      for (auto& b : bundles) {
        if (on_bundle_) on_bundle_(std::move(b), now);
      }
      for (auto& a : audio) on_audio_(std::move(a), session_.audio_mode(), now);
      // After the session's events: its kConnected comes before the
      // appearance a cache had for it.
      if (auto a = session_.TakeAppearance(); a && on_appearance_) on_appearance_(std::move(*a));
    });
    Tick();
  });
}

void ReceiverLink::BeforeTick() {
  std::lock_guard<std::mutex> lock(mu_);
  session_.SetPlayoutCounters(playout_pending_);
}

void ReceiverLink::SetPlayoutCounters(const Counters& playout) {
  std::lock_guard<std::mutex> lock(mu_);
  playout_pending_ = playout;
}

void ReceiverLink::Publish() {
  snapshot_.state = session_.state();
  snapshot_.session_id = session_.session_id();
  snapshot_.peer = session_.peer();
  snapshot_.peer_name = session_.peer_name();
  snapshot_.audio_mode = session_.audio_mode();
  snapshot_.counters = session_.counters();
  snapshot_.channel_frames = session_.channel().frames();
  snapshot_.channel_frames_lost = session_.channel().frames_lost();
}

ReceiverLink::Snapshot ReceiverLink::snapshot() const {
  std::lock_guard<std::mutex> lock(mu_);
  return snapshot_;
}

}  // namespace mimic
