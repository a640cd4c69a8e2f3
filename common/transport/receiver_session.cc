#include "common/transport/receiver_session.h"

#include <algorithm>
#include <cstring>

#include "common/transport/datagram.h"
#include "common/transport/wire_limits.h"

namespace mimic {

namespace {

// A cookie is good for the epoch it was made in and the next: 10-20 s, far
// longer than any Hello round trip, far shorter than a receiver restart.
constexpr Micros kCookieEpochUs = 10'000'000;

}  // namespace

ReceiverSession::ReceiverSession(SessionConfig config)
    : config_(std::move(config)), cookie_secret_(RandomCookieSecret()) {
  if (config_.key) config_.capabilities |= wire::CAPABILITY_AEAD;
  if (config_.peer_name.size() > kMaxPeerNameBytes) config_.peer_name.resize(kMaxPeerNameBytes);
}

void ReceiverSession::Emit(SessionEventKind kind, std::string detail) {
  events_.push_back({kind, session_id_, peer_, SanitizeForLog(detail)});
}

std::vector<SessionEvent> ReceiverSession::TakeEvents() {
  std::vector<SessionEvent> out;
  out.swap(events_);
  return out;
}

void ReceiverSession::SetPlayoutCounters(const Counters& p) { playout_ = p; }

bool ReceiverSession::NonceSeen(uint64_t nonce) const {
  return std::find(seen_nonces_.begin(), seen_nonces_.end(), nonce) != seen_nonces_.end();
}

void ReceiverSession::SendSessionMessage(wire::Datagram& d, Outbox* out) {
  QueueDatagram(d, key(), Direction::kReceiverToSender, session_id_, ++tx_sequence_, peer_, out,
                &counters_);
}

void ReceiverSession::SendAccept(Outbox* out) {
  wire::Datagram d;
  auto* a = d.mutable_accept();
  a->set_protocol_version(config_.protocol_version);
  a->set_muscle_set_id(config_.muscle_set_id);
  a->set_muscle_set_version(config_.muscle_set_version);
  a->set_control_count(config_.control_count);
  a->set_client_nonce(client_nonce_);
  a->set_session_id(session_id_);
  a->set_capabilities(granted_caps_);
  a->set_peer_name(config_.peer_name);
  a->set_audio_mode(static_cast<uint32_t>(audio_mode_));
  if (offer_) FillAppearanceState(a->mutable_appearance());
  QueueDatagram(d, key(), Direction::kReceiverToSender, 0, RandomU64(), peer_, out, &counters_);
}

void ReceiverSession::SendReject(const PeerAddress& to, uint64_t nonce, const std::string& reason,
                                 Outbox* out) {
  wire::Datagram d;
  d.mutable_reject()->set_client_nonce(nonce);
  d.mutable_reject()->set_reason(reason.substr(0, kMaxReasonBytes));
  QueueDatagram(d, key(), Direction::kReceiverToSender, 0, RandomU64(), to, out, &counters_);
}

void ReceiverSession::MaybeByeUnknown(const PeerAddress& to, uint64_t sid, Micros now,
                                      Outbox* out) {
  if (now - last_unknown_bye_ < 500'000) return;
  last_unknown_bye_ = now;
  wire::Datagram d;
  d.mutable_bye()->set_session_id(sid);
  d.mutable_bye()->set_reason("unknown session");
  // A random envelope sequence: we hold no window state for that session.
  QueueDatagram(d, key(), Direction::kReceiverToSender, sid, RandomU64() >> 1, to, out, &counters_);
}

void ReceiverSession::OnUnopenedHello(const PeerAddress& from, uint64_t echo, size_t datagram_bytes,
                                      Micros now, Outbox* out) {
  ++counters_.key_mismatches;
  // Spoofed sources cannot flood the log: a new address at most once a
  // second, the same one every 5 s.
  const Micros since = now - last_mismatch_event_;
  if (since >= 5'000'000 || (since >= 1'000'000 && !(from == last_mismatch_from_))) {
    last_mismatch_event_ = now;
    last_mismatch_from_ = from;
    events_.push_back({SessionEventKind::kKeyMismatch, 0, from,
                       key() ? "its Hello does not open with our passphrase: the passphrases differ"
                               " (or it has none)"
                             : "it seals its Hello with a passphrase and we have none"});
  }
  // A reply says only what silence would (no Challenge comes back to a
  // Hello we cannot open), so it is no oracle; the rate limit and the size
  // bound keep it from being an amplifier for spoofed Hellos.
  if (now - last_mismatch_reply_ < 250'000) return;
  wire::Datagram d;
  d.mutable_key_mismatch()->set_echo(echo);
  d.mutable_key_mismatch()->set_receiver_keyed(key() != nullptr);
  std::string bytes = d.SerializeAsString();
  if (bytes.size() > datagram_bytes) return;
  last_mismatch_reply_ = now;
  out->push_back({from, std::move(bytes)});
  ++counters_.datagrams_sent;
}

void ReceiverSession::OnWrongPeer(const PeerAddress& from, Micros now) {
  counters_.Reject(RejectReason::kWrongPeer);
  const Micros since = now - last_wrong_peer_event_;
  if (since < 1'000'000 || (since < 10'000'000 && from == last_wrong_peer_)) return;
  last_wrong_peer_event_ = now;
  last_wrong_peer_ = from;
  events_.push_back({SessionEventKind::kWrongPeer, session_id_, from,
                     "in a session with " + peer_.ToString() + (peer_name_.empty() ? "" : " (") +
                         peer_name_ + (peer_name_.empty() ? "" : ")") + "; one sender at a time"});
}

bool ReceiverSession::CookieValid(const PeerAddress& from, const wire::Hello& h, Micros now) const {
  if (h.cookie().size() != kCookieBytes) return false;
  const uint64_t epoch = static_cast<uint64_t>(std::max<Micros>(now, 0) / kCookieEpochUs);
  const std::string peer = from.ToString();
  for (uint64_t e : {epoch, epoch - 1}) {
    const std::string want = HandshakeCookie(cookie_secret_, peer, h.client_nonce(), e);
    if (ConstantTimeEqual(want, h.cookie())) return true;
  }
  return false;
}

void ReceiverSession::HandleHello(const PeerAddress& from, const wire::Hello& h,
                                  size_t datagram_bytes, Micros now, Outbox* out) {
  std::string reason;
  if (h.protocol_version() != config_.protocol_version) {
    reason = "protocol version " + std::to_string(h.protocol_version()) + ", want " +
             std::to_string(config_.protocol_version);
  } else if (h.muscle_set_id() != config_.muscle_set_id ||
             h.muscle_set_version() != config_.muscle_set_version) {
    reason = "muscle set " + std::to_string(h.muscle_set_id()) + "/v" +
             std::to_string(h.muscle_set_version()) + ", want " +
             std::to_string(config_.muscle_set_id) + "/v" +
             std::to_string(config_.muscle_set_version);
  } else if (h.control_count() != config_.control_count) {
    reason = "control count " + std::to_string(h.control_count()) + ", want " +
             std::to_string(config_.control_count);
  }
  if (!reason.empty()) {
    counters_.Reject(RejectReason::kIncompatible);
    events_.push_back({SessionEventKind::kHelloRefused, 0, from, SanitizeForLog(reason)});
    SendReject(from, h.client_nonce(), reason, out);
    return;
  }
  if (state_ == State::kOpen && h.client_nonce() == client_nonce_) {
    ++counters_.datagrams_received;
    last_heard_ = now;
    SendAccept(out);  // our Accept was lost; the sender is still asking
    return;
  }
  if (NonceSeen(h.client_nonce())) {
    counters_.Reject(RejectReason::kReplay);
    return;
  }
  if (!CookieValid(from, h, now)) {
    ++counters_.datagrams_received;
    ++counters_.hellos_challenged;
    wire::Datagram d;
    d.mutable_challenge()->set_client_nonce(h.client_nonce());
    d.mutable_challenge()->set_cookie(
        HandshakeCookie(cookie_secret_, from.ToString(), h.client_nonce(),
                        static_cast<uint64_t>(std::max<Micros>(now, 0) / kCookieEpochUs)));
    // Never more bytes back than came in: a spoofed Hello cannot make this
    // port an amplifier.
    // (A 56-bit envelope sequence: a varint a byte or two shorter than the
    // Hello's 64-bit one, so a sealed Challenge fits in the same budget.)
    const std::string bytes =
        EncodeDatagram(d, key(), Direction::kReceiverToSender, 0, RandomU64() >> 8);
    if (bytes.size() > datagram_bytes) return;
    out->push_back({from, bytes});
    ++counters_.datagrams_sent;
    return;
  }
  ++counters_.datagrams_received;
  if (state_ == State::kOpen) Emit(SessionEventKind::kPeerRestarted, "new client nonce");
  state_ = State::kOpen;
  peer_ = from;
  peer_name_ = SanitizeForLog(h.peer_name());
  peer_frame_rate_ = h.frame_rate_millihz();
  client_nonce_ = h.client_nonce();
  seen_nonces_[seen_next_] = client_nonce_;
  seen_next_ = (seen_next_ + 1) % seen_nonces_.size();
  session_id_ = 0;
  while (session_id_ == 0) session_id_ = RandomU64();
  granted_caps_ = h.capabilities() & config_.capabilities;
  // A mode we do not know (a newer sender) is not refused: the call goes
  // on without audio.
  audio_mode_ = config_.accept_audio ? AudioModeFromWire(h.audio_mode()).value_or(AudioMode::kNone)
                                     : AudioMode::kNone;
  tx_sequence_ = 0;
  peer_send_time_ = 0;
  peer_clock_offset_ = static_cast<Micros>(h.send_time_us()) - now;
  rx_window_.Reset();
  channel_.Reset();
  stream_protected_ = false;
  reported_channel_lost_ = 0;
  // The playout counters run on across sessions; only news counts.
  reported_undecodable_ = playout_.frames_undecodable;
  last_heard_ = now;
  next_keepalive_ = now + config_.keepalive_interval_us;
  ++counters_.sessions_opened;
  session_open_us_ = now;
  OfferAppearance(h, now);
  SendAccept(out);
  Emit(SessionEventKind::kConnected, peer_name_);
}

void ReceiverSession::OnDatagram(const PeerAddress& from, std::string_view bytes, Micros now,
                                 Outbox* out, std::vector<EncodedBundle>* bundles,
                                 std::vector<EncodedAudio>* audio) {
  // Bound to one peer: nothing from anyone else is even parsed.
  if (state_ == State::kOpen && !(from == peer_)) {
    OnWrongPeer(from, now);
    return;
  }
  DecodedDatagram dd;
  CompactContext ctx;
  if (state_ == State::kOpen) {
    ctx.session_id = session_id_;
    ctx.audio_mode = audio_mode_;
    ctx.expected_sender_time_us = now + peer_clock_offset_;
  }
  if (auto why = DecodeDatagram(bytes, key(), Direction::kSenderToReceiver, &dd,
                                state_ == State::kOpen ? &ctx : nullptr)) {
    counters_.Reject(*why);
    if (dd.unopened_hello_echo != 0) {
      OnUnopenedHello(from, dd.unopened_hello_echo, bytes.size(), now, out);
    }
    // An unkeyed compact FramePacket of a session we do not know (we
    // restarted): the Bye makes its sender re-hello at once.
    if (dd.unknown_session_id != 0) MaybeByeUnknown(from, dd.unknown_session_id, now, out);
    return;
  }
  const wire::Datagram& m = dd.message;
  uint64_t sid = 0;
  switch (m.body_case()) {
    case wire::Datagram::kHello:
      HandleHello(from, m.hello(), bytes.size(), now, out);
      return;
    case wire::Datagram::kKeepalive:
      sid = m.keepalive().session_id();
      break;
    case wire::Datagram::kBye:
      sid = m.bye().session_id();
      break;
    case wire::Datagram::kFrames:
      sid = m.frames().session_id();
      break;
    case wire::Datagram::kAppearanceChunk:
      sid = m.appearance_chunk().session_id();
      break;
    default:
      counters_.Reject(RejectReason::kMalformed);  // Accept/Reject are not for us
      return;
  }
  if (state_ != State::kOpen || sid != session_id_) {
    counters_.Reject(RejectReason::kWrongSession);
    if (!m.has_bye()) MaybeByeUnknown(from, sid, now, out);
    return;
  }
  if (!AcceptInSession(dd, &rx_window_, &counters_)) return;
  last_heard_ = now;
  if (m.has_appearance_chunk()) {
    OnAppearanceChunk(m.appearance_chunk(), bytes.size(), now);
    return;
  }
  counters_.bytes_received += bytes.size();
  if (m.has_bye()) {
    Emit(SessionEventKind::kClosedByPeer, m.bye().reason());
    state_ = State::kListening;
    return;
  }
  if (m.has_keepalive()) {
    peer_send_time_ = m.keepalive().send_time_us();
    return;
  }
  if (m.frames().has_audio()) {
    // Audio in a session that was granted none is a peer out of step:
    // dropped and counted, the face frames beside it still used.
    if (audio_mode_ == AudioMode::kNone || audio == nullptr) {
      ++counters_.audio_blocks_refused;
    } else {
      ++counters_.audio_blocks_received;
      counters_.audio_payload_bytes_received += m.frames().audio().payload().size();
      audio->push_back(AudioFromPacket(m.frames()));
    }
  }
  if (m.frames().frame_count() == 0) return;  // audio alone
  ++counters_.bundles_received;
  counters_.payload_bytes_received += m.frames().payload().size();
  // A bundle that leaves its interval out (wire v2) is spaced at the rate
  // the Hello announced; that rate was validated, so the interval is in range.
  // Redundant copies of earlier bundles first, oldest first, so that one
  // filling a hole is in the jitter buffer before the bundle after it.
  if (!m.frames().repeat())
    channel_.OnFirstCopy(m.frames().first_frame(), m.frames().frame_count());
  stream_protected_ = m.frames().redundant_size() > 0 || m.frames().repeat();
  const uint32_t nominal = NominalFrameIntervalUs(peer_frame_rate_);
  for (const wire::FramePacket& r : m.frames().redundant()) {
    bundles->push_back(BundleFromPacket(r, nominal));
  }
  bundles->push_back(BundleFromPacket(m.frames(), nominal));
}

void ReceiverSession::OnTimer(Micros now, Outbox* out) {
  if (state_ != State::kOpen) return;
  if (now - last_heard_ > config_.peer_timeout_us) {
    ++counters_.peer_timeouts;
    Emit(SessionEventKind::kPeerLost,
         "no datagram for " + std::to_string(config_.peer_timeout_us / 1000) + " ms");
    state_ = State::kListening;
    return;
  }
  if (now >= next_keepalive_) {
    SendKeepalive(now, out);
  } else if (now - last_early_report_ >= kEarlyReportUs && ReportIsUrgent()) {
    // Spaced from the last early one only: a regular report just before
    // said nothing of this.
    SendKeepalive(now, out);
    last_early_report_ = now;
  }
}

void ReceiverSession::OfferAppearance(const wire::Hello& h, Micros now) {
  offer_.reset();
  appearance_wanted_ = false;
  appearance_ready_.reset();
  chunks_since_report_ = 0;
  if (!h.has_appearance()) {
    // Said too: this sender shows no face of its own (the last one's goes).
    appearance_ready_ = ReceivedAppearance{{}, {}, false, now, now};
    return;
  }
  BlobOffer offer;
  offer.size = h.appearance().size();
  std::memcpy(offer.hash.data(), h.appearance().hash().data(), kBlobHashBytes);
  offer_ = offer;
  if (!config_.accept_appearance) return;  // declined: not wanted
  if (config_.appearance_lookup) {
    if (auto bytes = config_.appearance_lookup(offer.hash)) {
      appearance_ready_ = ReceivedAppearance{std::move(*bytes), offer.hash, true, now, now};
      return;
    }
  }
  if (!appearance_rx_.Offer(offer).ok()) {
    ++counters_.appearance_chunks_refused;  // over the limits: declined
    return;
  }
  if (appearance_rx_.payload()) {
    // Completed in an earlier session (the sender restarted before it
    // heard): nothing more to send.
    appearance_ready_ = ReceivedAppearance{*appearance_rx_.payload(), offer.hash, false, now, now};
    return;
  }
  appearance_wanted_ = true;
}

void ReceiverSession::FillAppearanceState(wire::AppearanceState* s) const {
  s->set_hash(offer_->hash.data(), kBlobHashBytes);
  s->set_wanted(appearance_wanted_);
  if (!appearance_wanted_) return;
  for (uint64_t word : appearance_rx_.Held()) s->add_held(word);
}

void ReceiverSession::OnAppearanceChunk(const wire::AppearanceChunk& c, size_t datagram_bytes,
                                        Micros now) {
  ++chunks_since_report_;
  if (!appearance_wanted_) return;  // settled: the report will say so
  const BlobReceiverStats before = appearance_rx_.stats();
  const std::string& data = c.data();
  if (!appearance_rx_.OnChunk({c.index(), std::vector<uint8_t>(data.begin(), data.end())})) {
    // Out of range, the wrong length, or the last chunk of a whole that
    // failed its hash (dropped whole, asked for again): refused. A
    // duplicate (a resend crossing our report) is not.
    const BlobReceiverStats& after = appearance_rx_.stats();
    if (after.refused > before.refused || after.hash_failures > before.hash_failures) {
      ++counters_.appearance_chunks_refused;
    }
    return;
  }
  ++counters_.appearance_chunks_received;
  counters_.appearance_bytes_received += datagram_bytes;
  if (const auto& payload = appearance_rx_.payload()) {
    appearance_wanted_ = false;
    appearance_ready_ = ReceivedAppearance{*payload, offer_->hash, false, session_open_us_, now};
  }
}

std::optional<ReceivedAppearance> ReceiverSession::TakeAppearance() {
  std::optional<ReceivedAppearance> out;
  out.swap(appearance_ready_);
  return out;
}

bool ReceiverSession::ReportIsUrgent() const {
  return chunks_since_report_ > 0 || playout_.frames_undecodable > reported_undecodable_ ||
         (!stream_protected_ && channel_.frames_lost() > reported_channel_lost_);
}

void ReceiverSession::SendKeepalive(Micros now, Outbox* out) {
  wire::Datagram d;
  auto* k = d.mutable_keepalive();
  k->set_session_id(session_id_);
  k->set_send_time_us(static_cast<uint64_t>(std::max<Micros>(now, 0)));
  k->set_echo_time_us(peer_send_time_);
  k->set_frames_received(playout_.frames_received);
  k->set_frames_lost(playout_.frames_lost);
  k->set_frames_late(playout_.frames_late);
  k->set_frames_duplicate(playout_.frames_duplicate);
  k->set_frames_undecodable(playout_.frames_undecodable);
  k->set_packets_rejected(counters_.rejected_total());
  k->set_channel_frames(channel_.frames());
  k->set_channel_frames_lost(channel_.frames_lost());
  if (offer_ && (appearance_wanted_ || chunks_since_report_ > 0)) {
    FillAppearanceState(k->mutable_appearance());
  }
  chunks_since_report_ = 0;
  SendSessionMessage(d, out);
  reported_undecodable_ = playout_.frames_undecodable;
  reported_channel_lost_ = channel_.frames_lost();
  // While the sender protects, the path loses: twice the reports, so the
  // sender's 3 s peer timeout has twelve chances, not six (at 30 % loss
  // six in a row went missing in about one 60 s run in twenty).
  next_keepalive_ =
      now + (stream_protected_ ? config_.keepalive_interval_us / 2 : config_.keepalive_interval_us);
}

void ReceiverSession::Close(const std::string& reason, Outbox* out) {
  if (state_ == State::kOpen) {
    wire::Datagram d;
    d.mutable_bye()->set_session_id(session_id_);
    d.mutable_bye()->set_reason(reason.substr(0, kMaxReasonBytes));
    SendSessionMessage(d, out);
  }
  state_ = State::kListening;
}

}  // namespace mimic
