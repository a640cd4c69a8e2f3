#include "sender/apps/uplink.h"

#include <chrono>

#include "common/appearance/appearance.h"
#include "common/base/log.h"
#include "common/transport/crypto.h"
#include "common/transport/host_port.h"

namespace mimic {

StatusOr<std::unique_ptr<Uplink>> Uplink::Create(const UplinkOptions& o, const Clock& clock) {
  // A name resolves once, here; the error says it is the peer.
  StatusOr<PeerAddress> resolved = ResolveHostPort(o.peer);
  if (!resolved.ok()) return resolved.status().WithContext("peer");
  const PeerAddress peer = *resolved;
  SenderLinkOptions lo;
  lo.receiver = peer;
  lo.bind_host = peer.is_v6 ? "::" : "0.0.0.0";
  lo.session.peer_name = o.name;
  std::unique_ptr<VoiceCapture> voice;
  MIMIC_ASSIGN_OR_RETURN(voice, OpenVoiceCapture(o.voice, o.loop, clock));
  if (voice) lo.session.audio_mode = voice->mode();
  if (!o.key.empty()) {
    MIMIC_ASSIGN_OR_RETURN(SessionKey key, DeriveSessionKey(o.key));
    lo.session.key = key;
  }
  std::unique_ptr<Uplink> u(new Uplink());
  u->options_ = o;
  u->voice_ = std::move(voice);
  MIMIC_ASSIGN_OR_RETURN(u->link_, SenderLink::Create(u->io_, lo, clock));
  u->link_->set_event_handler([](const SessionEvent& e) {
    // A key mismatch ends the run (Sender::Run's error says so).
    if (e.kind != SessionEventKind::kKeyMismatch) MIMIC_LOG_INFO("%s", EventLine(e).c_str());
  });
  return u;
}

Status Uplink::OfferAppearance(const profile::Appearance& appearance) {
  MIMIC_ASSIGN_OR_RETURN(const Appearance a, FromProto(appearance));
  const std::string bytes = SerializeAppearance(a);
  MIMIC_RETURN_IF_ERROR(link_->SetAppearance(std::vector<uint8_t>(bytes.begin(), bytes.end())));
  MIMIC_LOG_INFO(
      "appearance: offering %zu bytes (a %zu-byte JPEG of your %s), sent once beside "
      "the stream",
      bytes.size(), a.jpeg.size(),
      a.source == AppearanceSource::kCamera ? "face" : "chosen picture");
  return Status::Ok();
}

void Uplink::Start(int64_t frames_per_bundle) {
  link_->Start();
  thread_ = std::thread([this] { io_.run(); });
  MIMIC_LOG_INFO("streaming to %s (%lld frame%s a packet%s)", options_.peer.c_str(),
                 static_cast<long long>(frames_per_bundle), frames_per_bundle == 1 ? "" : "s",
                 options_.key.empty() ? "" : ", authenticated and encrypted");
  if (voice_) voice_->Start(link_.get());
}

Uplink::~Uplink() {
  if (!thread_.joinable()) return;  // never started: no session to end
  voice_.reset();
  link_->Stop("sender finished");
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  io_.stop();
  thread_.join();
}

}  // namespace mimic
