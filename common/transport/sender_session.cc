#include "common/transport/sender_session.h"

#include <algorithm>
#include <cstring>

#include "common/transport/datagram.h"
#include "common/transport/wire_limits.h"

namespace mimic {

SenderSession::SenderSession(SessionConfig config, PeerAddress receiver)
    : config_(std::move(config)),
      receiver_(receiver),
      rng_(config_.seed != 0 ? config_.seed : RandomU64()),
      mux_(config_.audio_mode, config_.audio_packet_us) {
  if (config_.key) config_.capabilities |= wire::CAPABILITY_AEAD;
  if (config_.peer_name.size() > kMaxPeerNameBytes) config_.peer_name.resize(kMaxPeerNameBytes);
}

void SenderSession::Emit(SessionEventKind kind, std::string detail) {
  events_.push_back({kind, session_id_, receiver_, SanitizeForLog(detail)});
}

std::vector<SessionEvent> SenderSession::TakeEvents() {
  std::vector<SessionEvent> out;
  out.swap(events_);
  return out;
}

void SenderSession::Start(Micros now, Outbox* out) {
  if (state_ != State::kIdle) return;
  Rehello(now, out);
}

Status SenderSession::SetAppearance(std::vector<uint8_t> bytes) {
  appearance_.reset();
  appearance_state_ = AppearanceState::kNone;
  MIMIC_ASSIGN_OR_RETURN(BlobSender blob, BlobSender::Create(std::move(bytes)));
  appearance_ = std::move(blob);
  appearance_state_ = AppearanceState::kOffered;
  return Status::Ok();
}

void SenderSession::Rehello(Micros now, Outbox* out) {
  state_ = State::kHelloSent;
  session_id_ = 0;
  repeats_left_ = 0;
  audio_mode_ = AudioMode::kNone;
  mux_.Reset();
  client_nonce_ = 0;
  while (client_nonce_ == 0) client_nonce_ = RandomU64();
  cookie_.clear();
  hello_attempt_ = 0;
  mismatch_reported_ = false;
  // Offered again: a restarted receiver may have lost what it had (it
  // says which chunks it kept).
  if (appearance_) appearance_state_ = AppearanceState::kOffered;
  SendHello(now, out);
}

void SenderSession::SendHello(Micros now, Outbox* out) {
  wire::Datagram d;
  auto* h = d.mutable_hello();
  h->set_protocol_version(config_.protocol_version);
  h->set_muscle_set_id(config_.muscle_set_id);
  h->set_muscle_set_version(config_.muscle_set_version);
  h->set_control_count(config_.control_count);
  h->set_frame_rate_millihz(config_.frame_rate_millihz);
  h->set_client_nonce(client_nonce_);
  h->set_capabilities(config_.capabilities);
  h->set_peer_name(config_.peer_name);
  h->set_audio_mode(static_cast<uint32_t>(config_.audio_mode));
  // Before a Challenge, 16 zero bytes hold the cookie's place: a Hello is
  // then never shorter than the Challenge it asks for, which the receiver
  // requires (no amplification), and all Hellos of a cycle are one size.
  h->set_cookie(cookie_.empty() ? std::string(kCookieBytes, '\0') : cookie_);
  // v5: the receiver's reference for our packets' 16-bit times.
  h->set_send_time_us(static_cast<uint64_t>(std::max<Micros>(now, 0)));
  if (appearance_) {
    h->mutable_appearance()->set_size(appearance_->offer().size);
    h->mutable_appearance()->set_hash(appearance_->offer().hash.data(), kBlobHashBytes);
  }
  const uint64_t sequence = RandomU64();
  hello_echoes_[hello_echo_next_] = key() ? sequence : client_nonce_;
  hello_echo_next_ = (hello_echo_next_ + 1) % hello_echoes_.size();
  QueueDatagram(d, key(), Direction::kSenderToReceiver, 0, sequence, receiver_, out, &counters_);
  // Exponential back-off with multiplicative jitter, so that many senders
  // restarted together do not retry in lock-step.
  const double base = std::min<double>(static_cast<double>(config_.hello_max_us),
                                       static_cast<double>(config_.hello_initial_us) *
                                           static_cast<double>(1u << std::min(hello_attempt_, 16)));
  std::uniform_real_distribution<double> jitter(1.0 - config_.hello_jitter,
                                                1.0 + config_.hello_jitter);
  next_hello_ = now + static_cast<Micros>(base * jitter(rng_));
  ++hello_attempt_;
}

void SenderSession::SendSessionMessage(wire::Datagram& d, Outbox* out) {
  if (d.has_frames()) {
    // v5: FramePackets go out in the compact framing (datagram.h).
    out->push_back({receiver_, EncodeFramePacket(d.frames(), key(), session_id_, ++tx_sequence_)});
    ++counters_.datagrams_sent;
    return;
  }
  QueueDatagram(d, key(), Direction::kSenderToReceiver, session_id_, ++tx_sequence_, receiver_, out,
                &counters_);
}

void SenderSession::OnDatagram(const PeerAddress& from, std::string_view bytes, Micros now,
                               Outbox* out) {
  if (!(from == receiver_)) {
    counters_.Reject(RejectReason::kWrongPeer);
    return;
  }
  DecodedDatagram dd;
  if (auto why = DecodeDatagram(bytes, key(), Direction::kReceiverToSender, &dd)) {
    counters_.Reject(*why);
    return;
  }
  const wire::Datagram& m = dd.message;
  switch (m.body_case()) {
    case wire::Datagram::kAccept: {
      const auto& a = m.accept();
      if (state_ != State::kHelloSent || a.client_nonce() != client_nonce_) {
        // A retransmitted Accept for the session we already have is harmless.
        if (state_ == State::kOpen && a.client_nonce() == client_nonce_ &&
            a.session_id() == session_id_) {
          ++counters_.datagrams_received;
          last_heard_ = now;
          return;
        }
        counters_.Reject(RejectReason::kWrongSession);
        return;
      }
      if (a.protocol_version() != config_.protocol_version ||
          a.muscle_set_id() != config_.muscle_set_id ||
          a.muscle_set_version() != config_.muscle_set_version ||
          a.control_count() != config_.control_count) {
        counters_.Reject(RejectReason::kIncompatible);
        return;
      }
      ++counters_.datagrams_received;
      state_ = State::kOpen;
      session_id_ = a.session_id();
      ++generation_;
      ++counters_.sessions_opened;
      tx_sequence_ = 0;
      intra_sent_ = false;
      rx_window_.Reset();
      peer_report_.Clear();
      have_report_ = false;
      loss_ = 0;
      protection_ = {};
      channel_frames_ = channel_lost_ = 0;
      peer_reads_repeats_ = false;
      repeats_left_ = 0;
      recent_.clear();
      // Audio only in the mode we offered, and only when granted.
      audio_mode_ = config_.audio_mode != AudioMode::kNone &&
                            a.audio_mode() == static_cast<uint32_t>(config_.audio_mode)
                        ? config_.audio_mode
                        : AudioMode::kNone;
      mux_.Reset();
      if (appearance_) {
        if (a.has_appearance()) {
          OnAppearanceState(a.appearance(), true);
        } else {
          appearance_state_ = AppearanceState::kDeclined;
          Emit(SessionEventKind::kAppearance, "the receiver takes none (the generic face)");
        }
      }
      next_chunk_ = now;
      rtt_us_ = -1;
      last_heard_ = now;
      next_keepalive_ = now;  // an immediate keepalive tells the receiver we heard
      // The status line names the voice mode the call got (or that the
      // receiver plays none).
      Emit(
          SessionEventKind::kConnected,
          a.peer_name() + (audio_mode_ != AudioMode::kNone
                               ? std::string("; voice ") + AudioModeName(audio_mode_)
                           : config_.audio_mode != AudioMode::kNone ? "; no voice (peer plays none)"
                                                                    : ""));
      OnTimer(now, out);
      return;
    }
    case wire::Datagram::kChallenge: {
      if (state_ != State::kHelloSent || m.challenge().client_nonce() != client_nonce_) {
        counters_.Reject(RejectReason::kWrongSession);
        return;
      }
      ++counters_.datagrams_received;
      // A fresh cookie each time: the receiver's epoch may have moved on.
      const bool first = cookie_.empty();
      cookie_ = m.challenge().cookie();
      // Answer at once the first time; later Challenges (to retries) are
      // answered by the back-off schedule, so a stream of forged or
      // replayed Challenges cannot make us send faster.
      if (first) {
        --hello_attempt_;
        SendHello(now, out);
      }
      return;
    }
    case wire::Datagram::kReject: {
      if (state_ != State::kHelloSent || m.reject().client_nonce() != client_nonce_) {
        counters_.Reject(RejectReason::kWrongSession);
        return;
      }
      ++counters_.datagrams_received;
      Emit(SessionEventKind::kRejectedByPeer, m.reject().reason());
      return;  // keep retrying on the back-off schedule
    }
    case wire::Datagram::kKeyMismatch: {
      const auto& k = m.key_mismatch();
      const bool ours =
          std::find(hello_echoes_.begin(), hello_echoes_.end(), k.echo()) != hello_echoes_.end();
      if (state_ != State::kHelloSent || !ours) {
        counters_.Reject(RejectReason::kWrongSession);
        return;
      }
      ++counters_.datagrams_received;
      ++counters_.key_mismatches;
      key_mismatch_ = !k.receiver_keyed() ? "the receiver has no passphrase and we have one"
                      : key() ? "the receiver cannot open our Hello: the passphrases differ"
                              : "the receiver requires a passphrase and we have none";
      if (!mismatch_reported_) {
        mismatch_reported_ = true;
        Emit(SessionEventKind::kKeyMismatch, key_mismatch_);
      }
      return;  // keep retrying: the receiver may be restarted with our key
    }
    case wire::Datagram::kKeepalive:
    case wire::Datagram::kBye: {
      const uint64_t sid = m.has_keepalive() ? m.keepalive().session_id() : m.bye().session_id();
      if (state_ != State::kOpen || sid != session_id_) {
        counters_.Reject(RejectReason::kWrongSession);
        return;
      }
      if (!AcceptInSession(dd, &rx_window_, &counters_)) return;
      last_heard_ = now;
      if (m.has_bye()) {
        Emit(SessionEventKind::kClosedByPeer, m.bye().reason());
        Rehello(now, out);
        return;
      }
      OnReport(m.keepalive(), now);
      if (m.keepalive().has_appearance()) OnAppearanceState(m.keepalive().appearance(), false);
      peer_report_ = m.keepalive();
      peer_send_time_ = m.keepalive().send_time_us();
      const uint64_t echo = m.keepalive().echo_time_us();
      if (echo != 0 && static_cast<Micros>(echo) <= now) rtt_us_ = now - static_cast<Micros>(echo);
      return;
    }
    default:
      counters_.Reject(RejectReason::kMalformed);  // Hello/FramePacket are not for us
      return;
  }
}

void SenderSession::OnTimer(Micros now, Outbox* out) {
  switch (state_) {
    case State::kIdle:
      return;
    case State::kHelloSent:
      if (now >= next_hello_) SendHello(now, out);
      return;
    case State::kOpen:
      muxed_.clear();
      mux_.Poll(now, &muxed_);
      SendMuxed(muxed_, now, out);
      SendAppearanceChunks(now, out);
      while (repeats_left_ > 0 && now >= next_repeat_) {
        SendSessionMessage(repeat_, out);
        last_sent_ = now;
        --repeats_left_;
        next_repeat_ += repeat_step_;
      }
      if (now - last_heard_ > config_.peer_timeout_us) {
        ++counters_.peer_timeouts;
        Emit(SessionEventKind::kPeerLost,
             "no reply for " + std::to_string(config_.peer_timeout_us / 1000) + " ms");
        Rehello(now, out);
        return;
      }
      if (now >= next_keepalive_ || now - last_sent_ >= config_.sender_idle_keepalive_us) {
        wire::Datagram d;
        auto* k = d.mutable_keepalive();
        k->set_session_id(session_id_);
        k->set_send_time_us(static_cast<uint64_t>(std::max<Micros>(now, 0)));
        k->set_echo_time_us(peer_send_time_);
        SendSessionMessage(d, out);
        last_sent_ = now;
        next_keepalive_ = now + config_.sender_rtt_keepalive_us;
      }
      return;
  }
}

Micros SenderSession::next_deadline() const {
  switch (state_) {
    case State::kIdle:
      return INT64_MAX;
    case State::kHelloSent:
      return next_hello_;
    case State::kOpen:
      return std::min({next_keepalive_, last_sent_ + config_.sender_idle_keepalive_us,
                       last_heard_ + config_.peer_timeout_us + 1, mux_.next_deadline(),
                       next_repeat_us(),
                       appearance_state_ == AppearanceState::kSending ? next_chunk_ : INT64_MAX});
  }
  return INT64_MAX;
}

void SenderSession::OnAppearanceState(const wire::AppearanceState& s, bool first) {
  if (!appearance_ || appearance_state_ == AppearanceState::kDeclined) return;
  const BlobHash& ours = appearance_->offer().hash;
  if (s.hash().size() != kBlobHashBytes ||
      std::memcmp(s.hash().data(), ours.data(), kBlobHashBytes) != 0) {
    return;  // about another offer (a stale report)
  }
  if (!s.wanted()) {
    if (appearance_state_ == AppearanceState::kDelivered) return;
    const int64_t sent = appearance_->chunks_sent();
    Emit(SessionEventKind::kAppearance,
         appearance_state_ == AppearanceState::kSending
             ? std::to_string(appearance_->offer().size) + " bytes delivered in " +
                   std::to_string(sent) + " chunk" + (sent == 1 ? "" : "s") +
                   " (one-time, apart from the stream)"
             : "the receiver has it already, or takes none: nothing sent");
    appearance_state_ = AppearanceState::kDelivered;
    return;
  }
  // Reports after the last chunk may still say wanted: settled is final.
  if (!first && appearance_state_ == AppearanceState::kDelivered) return;
  const ChunkBitmap held(s.held().begin(), s.held().end());
  if (first)
    appearance_->Restart(held);
  else
    appearance_->OnAck(held);
  appearance_state_ = AppearanceState::kSending;
}

void SenderSession::SendAppearanceChunks(Micros now, Outbox* out) {
  if (appearance_state_ != AppearanceState::kSending || now < next_chunk_) return;
  // Paced: one chunk an interval, never a burst to catch up after a stall.
  next_chunk_ = std::max(next_chunk_ + kAppearanceChunkIntervalUs, now);
  for (BlobChunk& c : appearance_->Due(now, 1)) {
    wire::Datagram d;
    auto* m = d.mutable_appearance_chunk();
    m->set_session_id(session_id_);
    m->set_index(c.index);
    m->set_data(c.bytes.data(), c.bytes.size());
    const size_t before = out->size();
    SendSessionMessage(d, out);
    if (out->size() > before) counters_.appearance_bytes_sent += out->back().bytes.size();
    ++counters_.appearance_chunks_sent;
    last_sent_ = now;
  }
}

SenderSession::Protection SenderSession::ProtectionFor(double loss) {
  // Copies for the frames, repeats for the waits (measured in
  // docs/wire-format.md): at 30 % loss, two copies already leave only
  // 0.3^3 of the frames, but only more datagrams shorten the runs of loss.
  if (loss >= 0.20) return {2, 2};
  if (loss >= 0.10) return {2, 1};
  if (loss >= 0.05) return {2, 0};
  if (loss > 0.002) return {1, 0};
  return {};
}

void SenderSession::OnReport(const wire::Keepalive& k, Micros now) {
  // Counters only grow within a session; a report that goes back is stale
  // (reordered) and says nothing new.
  const wire::Keepalive& p = peer_report_;
  const bool playout_grew = have_report_ && k.frames_received() >= p.frames_received() &&
                            k.frames_lost() >= p.frames_lost() &&
                            k.frames_late() >= p.frames_late() &&
                            k.frames_undecodable() >= p.frames_undecodable();
  double sampled = -1;  // the loss since the previous report, if known
  if (k.channel_frames() > 0) {
    // The channel's own loss, counted from the session's start: even the
    // first report counts. Lost frames can go back (a late packet).
    if (k.channel_frames() > channel_frames_) {
      const double frames = static_cast<double>(k.channel_frames() - channel_frames_);
      const double lost =
          static_cast<double>(k.channel_frames_lost()) - static_cast<double>(channel_lost_);
      sampled = std::clamp(lost / frames, 0.0, 1.0);
      channel_frames_ = k.channel_frames();
      channel_lost_ = k.channel_frames_lost();
    }
  } else if (playout_grew) {
    // An older receiver: what its playout missed, which protection hides.
    const double received = static_cast<double>(k.frames_received() - p.frames_received());
    const double missed = static_cast<double>((k.frames_lost() - p.frames_lost()) +
                                              (k.frames_late() - p.frames_late()));
    if (received + missed > 0) sampled = missed / (received + missed);
  }
  if (sampled >= 0) {
    loss_ = sampled > loss_ ? sampled : loss_ + 0.5 * (sampled - loss_);
    if (sampled > 0) last_loss_us_ = now;
  }
  // A refresh request: the receiver is stuck until an intra frame.
  if (playout_grew && k.frames_undecodable() > p.frames_undecodable()) {
    ++generation_;
    last_loss_us_ = now;
  }
  have_report_ = true;
  if (now - last_loss_us_ > kProtectionHoldUs) loss_ = 0;
  Protection wanted = ProtectionFor(loss_);
  // A receiver that reports no channel counters predates repeats and
  // would refuse them (the kind bit was reserved).
  if (k.channel_frames() > 0) peer_reads_repeats_ = true;
  if (!peer_reads_repeats_) wanted.repeats = 0;
  // Up at once, down only when the loss has not asked for this much for
  // the hold: loss comes in bursts.
  const bool needs_more =
      wanted.redundancy > protection_.redundancy || wanted.repeats > protection_.repeats;
  const bool needs_all =
      wanted.redundancy >= protection_.redundancy && wanted.repeats >= protection_.repeats;
  if (needs_all) last_needed_us_ = now;
  if (needs_more || now - last_needed_us_ > kProtectionHoldUs) {
    protection_ = wanted;
    last_needed_us_ = now;
  }
}

bool SenderSession::SendBundle(const EncodedBundle& bundle, Micros now, Outbox* out) {
  if (state_ != State::kOpen) return false;
  if (!ValidateBundle(bundle).ok()) return false;
  if (!intra_sent_ && !bundle.starts_with_intra) return false;
  intra_sent_ = true;
  if (audio_mode_ == AudioMode::kNone) {
    SendPacket(&bundle, nullptr, now, out);
  } else {
    muxed_.clear();
    mux_.AddFace(bundle, now, &muxed_);
    SendMuxed(muxed_, now, out);
  }
  return true;
}

bool SenderSession::SendAudio(const EncodedAudio& audio, Micros now, Outbox* out) {
  if (state_ != State::kOpen || audio_mode_ == AudioMode::kNone) return false;
  if (!ValidateAudioBlock(audio).ok()) return false;
  muxed_.clear();
  mux_.AddAudio(audio, now, &muxed_);
  SendMuxed(muxed_, now, out);
  return true;
}

void SenderSession::SendMuxed(std::vector<MuxedPacket>& packets, Micros now, Outbox* out) {
  for (MuxedPacket& p : packets) {
    SendPacket(p.face ? &*p.face : nullptr, p.audio ? &*p.audio : nullptr, now, out);
  }
  packets.clear();
}

void SenderSession::SendPacket(const EncodedBundle* face, const EncodedAudio* audio, Micros now,
                               Outbox* out) {
  wire::Datagram d;
  if (face == nullptr) {
    d.mutable_frames()->set_session_id(session_id_);
  } else {
    const uint32_t nominal = NominalFrameIntervalUs(config_.frame_rate_millihz);
    d = FramePacketDatagram(*face, session_id_, nominal);
    // Redundancy: the bundles before this one, oldest first, as many as fit.
    const int n = std::min<int>(protection_.redundancy, static_cast<int>(recent_.size()));
    for (int i = static_cast<int>(recent_.size()) - n; i < static_cast<int>(recent_.size()); ++i) {
      wire::FramePacket* r = d.mutable_frames()->add_redundant();
      FillPacketFromBundle(recent_[i], r, nominal);
    }
  }
  if (audio != nullptr) {
    AttachAudio(*audio, d.mutable_frames());
    // A full face bundle and a full audio block may not fit one datagram:
    // then the audio goes in its own.
    if (face != nullptr && d.ByteSizeLong() + 64 > kMaxDatagramBytes) {
      d.mutable_frames()->clear_audio();
      SendPacket(nullptr, audio, now, out);
      audio = nullptr;
    } else {
      ++counters_.audio_blocks_sent;
      counters_.audio_payload_bytes_sent += audio->payload.size();
    }
  }
  // Sealing adds up to ~60 bytes; leave the copies out rather than exceed.
  while (d.frames().redundant_size() > 0 && d.ByteSizeLong() + 64 > kMaxDatagramBytes) {
    d.mutable_frames()->mutable_redundant()->DeleteSubrange(0, 1);
  }
  SendSessionMessage(d, out);
  last_sent_ = now;
  if (face == nullptr) return;
  const EncodedBundle& bundle = *face;
  // Repeats, evenly spread until the next packet is due; a newer packet
  // replaces the copies still pending (its redundancy carries these frames).
  repeats_left_ = protection_.repeats;
  if (repeats_left_ > 0) {
    repeat_ = std::move(d);
    repeat_.mutable_frames()->clear_audio();  // the voice is never played twice
    repeat_.mutable_frames()->set_repeat(true);
    const Micros interval = bundle.frame_interval_us != 0
                                ? bundle.frame_interval_us
                                : NominalFrameIntervalUs(config_.frame_rate_millihz);
    const Micros period = interval * bundle.frame_count;
    repeat_step_ = std::max<Micros>(1, period / (repeats_left_ + 1));
    next_repeat_ = now + repeat_step_;
  }
  recent_.push_back(bundle);
  while (recent_.size() > static_cast<size_t>(kMaxRedundantBundles)) recent_.pop_front();
  // While protecting, intra frames often enough that a frame lost in every
  // copy costs a few frames, not an intra period.
  frames_since_intra_ =
      bundle.starts_with_intra ? bundle.frame_count : frames_since_intra_ + bundle.frame_count;
  if (protection_.redundancy > 0 && frames_since_intra_ >= kProtectedIntraFrames) {
    ++generation_;
    frames_since_intra_ = 0;
  }
}

void SenderSession::Close(const std::string& reason, Micros now, Outbox* out) {
  if (state_ == State::kOpen) {
    muxed_.clear();
    mux_.Flush(&muxed_);  // the last words before the Bye
    SendMuxed(muxed_, now, out);
    wire::Datagram d;
    d.mutable_bye()->set_session_id(session_id_);
    d.mutable_bye()->set_reason(reason.substr(0, kMaxReasonBytes));
    SendSessionMessage(d, out);
  }
  state_ = State::kIdle;
  session_id_ = 0;
  repeats_left_ = 0;
}

}  // namespace mimic
