#include "receiver/pipeline/network_source.h"

#include <chrono>
#include <cstdio>
#include <utility>

#include "common/base/log.h"
#include "common/transport/crypto.h"
#include "common/transport/host_port.h"

namespace mimic {

StatusOr<NetworkSourceOptions> ListenOptions(const std::string& listen,
                                             const std::string& passphrase,
                                             const std::string& name) {
  NetworkSourceOptions o;
  auto hp = ParseHostPort(listen, {.default_host = "0.0.0.0", .allow_port_zero = true});
  if (!hp.ok()) return hp.status().WithContext("--listen");
  o.link.bind_host = hp->host;
  o.link.bind_port = hp->port;
  o.link.session.peer_name = name;
  if (!passphrase.empty()) {
    MIMIC_ASSIGN_OR_RETURN(SessionKey key, DeriveSessionKey(passphrase));
    o.link.session.key = key;
  }
  return o;
}

NetworkSource::NetworkSource(std::unique_ptr<BundleDecoder> decoder,
                             const NetworkSourceOptions& options)
    : pipeline_(std::move(decoder), options.jitter, options.playout),
      finish_on_bye_(options.finish_on_bye),
      on_event_(options.on_event) {}

NetworkSource::~NetworkSource() = default;

StatusOr<std::unique_ptr<NetworkSource>> NetworkSource::Create(
    boost::asio::io_context& io, NetworkSourceOptions options,
    std::unique_ptr<BundleDecoder> decoder, const Clock& clock) {
  std::unique_ptr<NetworkSource> s(new NetworkSource(std::move(decoder), options));
  const bool sealed = options.link.session.key.has_value();
  options.link.session.accept_audio = static_cast<bool>(options.on_audio);
  MIMIC_ASSIGN_OR_RETURN(s->link_, ReceiverLink::Create(io, std::move(options.link), clock));
  NetworkSource* p = s.get();
  p->link_->set_bundle_handler([p](EncodedBundle&& b, Micros t) { p->OnBundle(std::move(b), t); });
  if (options.on_audio) p->link_->set_audio_handler(options.on_audio);
  p->link_->set_appearance_handler([p](ReceivedAppearance&& a) {
    std::lock_guard<std::mutex> lock(p->state_mu_);
    p->appearance_ = std::move(a);
  });
  p->link_->set_event_handler([p](const SessionEvent& e, Micros t) {
    p->pipeline_.OnSessionEvent(e, t);
    if (e.kind == SessionEventKind::kClosedByPeer) p->peer_left_ = true;
    p->OnCallEvent(e);
    if (e.kind == SessionEventKind::kKeyMismatch && !p->key_mismatch_) {
      p->key_mismatch_line_ = EventLine(e);
      p->key_mismatch_ = true;
    }
    if (e.kind == SessionEventKind::kKeyMismatch || e.kind == SessionEventKind::kWrongPeer) {
      MIMIC_LOG_WARN("%s", EventLine(e).c_str());
    } else {
      MIMIC_LOG_INFO("%s", EventLine(e).c_str());
    }
    if (p->on_event_) p->on_event_(e);
  });
  p->link_->Start();
  const std::string local = p->link_->snapshot().local.ToString();
  MIMIC_LOG_INFO("listening on %s%s", local.c_str(), sealed ? " (authenticated, encrypted)" : "");
  {
    std::lock_guard<std::mutex> lock(p->state_mu_);
    p->call_ = {CallPhase::kWaiting, "", local, "waiting for the peer on " + local};
  }
  return s;
}

void NetworkSource::OnBundle(EncodedBundle&& bundle, Micros arrival) {
  const Micros transit = arrival - bundle.capture_time_us;
  const bool playable = pipeline_.PushBundle(std::move(bundle), arrival);
  // The counters go to the link now, not at the next render: a bundle that
  // does not decode wakes no render, yet its count is the refresh request.
  link_->SetPlayoutCounters(pipeline_.counters());
  {
    std::lock_guard<std::mutex> lock(wake_mu_);
    // Only news wakes a render on arrival: under loss most datagrams carry
    // copies of frames already here, and rendering for them starves the rest.
    arrived_ = arrived_ || playable;
    transit_.Add(transit);
    transit_base_ = pipeline_.transit_base_us();
    playout_delay_ = pipeline_.playout_delay_us();
  }
  wake_.notify_one();
}

RenderedFrame NetworkSource::Render(Micros now) {
  link_->SetPlayoutCounters(pipeline_.counters());
  return pipeline_.Render(now);
}

void NetworkSource::WaitForData(Micros deadline, const Clock& clock) {
  const Micros now = clock.NowMicros();
  std::unique_lock<std::mutex> lock(wake_mu_);
  if (deadline > now) {
    wake_.wait_for(lock, std::chrono::microseconds(deadline - now), [this] { return arrived_; });
  }
  arrived_ = false;
}

void NetworkSource::OnCallEvent(const SessionEvent& e) {
  const std::string who = peer_name_.empty() ? e.peer.ToString() : peer_name_;
  CallStatus status{.address = e.peer.ToString()};
  switch (e.kind) {
    case SessionEventKind::kConnected:
    case SessionEventKind::kPeerRestarted:
      if (!e.detail.empty() && e.kind == SessionEventKind::kConnected) peer_name_ = e.detail;
      status.phase = CallPhase::kConnected;
      status.text =
          "connected: " +
          (peer_name_.empty() ? e.peer.ToString() : peer_name_ + " (" + e.peer.ToString() + ")");
      break;
    case SessionEventKind::kPeerLost:
      status.phase = CallPhase::kPeerLost;
      status.text = "peer lost: " + who + "; waiting for them";
      break;
    case SessionEventKind::kClosedByPeer:
      status.phase = CallPhase::kClosed;
      status.text = "closed by " + who;
      break;
    case SessionEventKind::kKeyMismatch:
      status.phase = CallPhase::kKeyMismatch;
      status.text = "key mismatch: " + e.peer.ToString() + "'s passphrase differs from ours";
      break;
    default:
      return;  // refused Hellos and other senders leave the state as it is
  }
  status.peer = peer_name_.empty() || status.phase == CallPhase::kKeyMismatch ? e.peer.ToString()
                                                                              : peer_name_;
  std::lock_guard<std::mutex> lock(state_mu_);
  call_ = std::move(status);
}

std::string NetworkSource::call_state() const {
  std::lock_guard<std::mutex> lock(state_mu_);
  return call_.text;
}

CallStatus NetworkSource::call_status() const {
  std::lock_guard<std::mutex> lock(state_mu_);
  return call_;
}

Status NetworkSource::failure() const {
  if (finish_on_bye_ && key_mismatch_ && !peer_left_) return Unavailable(key_mismatch_line_);
  return Status::Ok();
}

std::optional<ReceivedAppearance> NetworkSource::TakeAppearance() {
  std::lock_guard<std::mutex> lock(state_mu_);
  std::optional<ReceivedAppearance> out;
  out.swap(appearance_);
  return out;
}

Counters NetworkSource::counters() const {
  return CombineCounters(link_->snapshot().counters, pipeline_.counters());
}

std::string NetworkSource::StatusLine() const {
  char line[512];
  std::snprintf(line, sizeof(line), "%s | %s | playout delay %.0f ms", call_state().c_str(),
                counters().Summary().c_str(), pipeline_.playout_delay_us() / 1000.0);
  return line;
}

Micros NetworkSource::transit_base_us() const {
  std::lock_guard<std::mutex> lock(wake_mu_);
  return transit_base_;
}

LatencyStats NetworkSource::transit() const {
  std::lock_guard<std::mutex> lock(wake_mu_);
  return transit_;
}

Micros NetworkSource::playout_delay_us() const {
  std::lock_guard<std::mutex> lock(wake_mu_);
  return playout_delay_;
}

}  // namespace mimic
