#include "common/transport/datagram.h"

#include "common/transport/wire_limits.h"

#include <google/protobuf/stubs/logging.h>

namespace mimic {
namespace {

using R = RejectReason;

bool TimeOk(uint64_t t) { return t <= kMaxWireTimeUs; }

std::optional<R> ValidateHello(const wire::Hello& h) {
  if (h.peer_name().size() > kMaxPeerNameBytes) return R::kOversized;
  if (h.frame_rate_millihz() < kMinFrameRateMilliHz ||
      h.frame_rate_millihz() > kMaxFrameRateMilliHz) {
    return R::kMalformed;
  }
  if (h.client_nonce() == 0) return R::kMalformed;
  if (!h.cookie().empty() && h.cookie().size() != kCookieBytes) return R::kMalformed;
  return std::nullopt;
}

// The session id a session message carries in its body (0 for handshake
// messages), and a way to set it.
uint64_t InnerSessionId(const wire::Datagram& d) {
  if (d.has_keepalive()) return d.keepalive().session_id();
  if (d.has_bye()) return d.bye().session_id();
  if (d.has_frames()) return d.frames().session_id();
  return 0;
}

void SetInnerSessionId(wire::Datagram& d, uint64_t sid) {
  if (d.has_keepalive()) d.mutable_keepalive()->set_session_id(sid);
  if (d.has_bye()) d.mutable_bye()->set_session_id(sid);
  if (d.has_frames()) d.mutable_frames()->set_session_id(sid);
}

bool IsHandshake(const wire::Datagram& d) {
  return d.has_hello() || d.has_accept() || d.has_reject() || d.has_challenge();
}

std::optional<R> ValidateAudio(const wire::AudioFrames& a, uint64_t packet_time_us) {
  if (a.payload().size() > kMaxAudioBlockBytes) return R::kOversized;
  if (a.frame_count() > kMaxAudioFramesPerBlock) return R::kOversized;
  if (a.frame_count() == 0 || a.payload().empty()) return R::kMalformed;
  if (a.time_offset_us() < -kMaxAudioOffsetUs || a.time_offset_us() > kMaxAudioOffsetUs)
    return R::kMalformed;
  const int64_t t = static_cast<int64_t>(packet_time_us) + a.time_offset_us();
  if (t < 0 || !TimeOk(static_cast<uint64_t>(t))) return R::kMalformed;
  return std::nullopt;
}

std::optional<R> ValidateFrames(const wire::FramePacket& f, bool redundant = false) {
  if (f.payload().size() > kMaxPayloadBytes) return R::kOversized;
  if (f.frame_count() > kMaxFramesPerPacket) return R::kOversized;
  if (f.redundant_size() > (redundant ? 0 : kMaxRedundantBundles)) return R::kMalformed;
  if (redundant ? f.session_id() != 0 : f.session_id() == 0) return R::kMalformed;
  // Face frames, or (voice) audio alone: then nothing of a face bundle.
  const bool audio_only = !redundant && f.has_audio() && f.frame_count() == 0;
  if (audio_only) {
    if (!f.payload().empty() || f.redundant_size() > 0 || f.starts_with_intra() ||
        f.frame_interval_us() != 0)
      return R::kMalformed;
  } else if (f.frame_count() == 0 || f.payload().empty()) {
    return R::kMalformed;
  }
  if (redundant && f.has_audio()) return R::kMalformed;
  if (f.has_audio()) {
    if (auto why = ValidateAudio(f.audio(), f.capture_time_us())) return why;
  }
  for (const wire::FramePacket& r : f.redundant()) {
    if (auto why = ValidateFrames(r, true)) return why;
  }
  // 0 = absent: the session's nominal interval (checked with the Hello).
  if (f.frame_interval_us() != 0 && (f.frame_interval_us() < kMinFrameIntervalUs ||
                                     f.frame_interval_us() > kMaxFrameIntervalUs)) {
    return R::kMalformed;
  }
  if (!TimeOk(f.capture_time_us())) return R::kMalformed;
  return std::nullopt;
}

}  // namespace

EncodedAudio AudioFromPacket(const wire::FramePacket& p) {
  EncodedAudio a;
  a.first_frame = p.audio().first_frame();
  a.frame_count = p.audio().frame_count();
  a.capture_time_us = static_cast<Micros>(p.capture_time_us()) + p.audio().time_offset_us();
  a.payload = p.audio().payload();
  return a;
}

void AttachAudio(const EncodedAudio& audio, wire::FramePacket* p) {
  if (p->frame_count() == 0) p->set_capture_time_us(static_cast<uint64_t>(audio.capture_time_us));
  auto* a = p->mutable_audio();
  a->set_first_frame(audio.first_frame);
  a->set_frame_count(audio.frame_count);
  a->set_time_offset_us(audio.capture_time_us - static_cast<Micros>(p->capture_time_us()));
  a->set_payload(audio.payload);
}

Status ValidateAudioBlock(const EncodedAudio& a) {
  if (a.frame_count == 0 || a.frame_count > kMaxAudioFramesPerBlock)
    return InvalidArgument("audio block of " + std::to_string(a.frame_count) + " frames");
  if (a.payload.empty() || a.payload.size() > kMaxAudioBlockBytes)
    return InvalidArgument("audio block of " + std::to_string(a.payload.size()) + " bytes");
  if (a.capture_time_us < 0 || static_cast<uint64_t>(a.capture_time_us) > kMaxWireTimeUs)
    return InvalidArgument("audio capture_time_us out of range");
  return Status::Ok();
}

std::optional<RejectReason> ValidateMessage(const wire::Datagram& d) {
  switch (d.body_case()) {
    case wire::Datagram::kHello:
      return ValidateHello(d.hello());
    case wire::Datagram::kAccept: {
      const auto& a = d.accept();
      if (a.peer_name().size() > kMaxPeerNameBytes) return R::kOversized;
      if (a.session_id() == 0 || a.client_nonce() == 0) return R::kMalformed;
      return std::nullopt;
    }
    case wire::Datagram::kReject:
      if (d.reject().reason().size() > kMaxReasonBytes) return R::kOversized;
      return std::nullopt;
    case wire::Datagram::kChallenge:
      if (d.challenge().client_nonce() == 0) return R::kMalformed;
      if (d.challenge().cookie().size() != kCookieBytes) return R::kMalformed;
      return std::nullopt;
    case wire::Datagram::kKeepalive: {
      const auto& k = d.keepalive();
      if (k.session_id() == 0) return R::kMalformed;
      if (!TimeOk(k.send_time_us()) || !TimeOk(k.echo_time_us())) return R::kMalformed;
      return std::nullopt;
    }
    case wire::Datagram::kBye:
      if (d.bye().reason().size() > kMaxReasonBytes) return R::kOversized;
      if (d.bye().session_id() == 0) return R::kMalformed;
      return std::nullopt;
    case wire::Datagram::kFrames:
      return ValidateFrames(d.frames());
    case wire::Datagram::kKeyMismatch:
      if (d.key_mismatch().echo() == 0) return R::kMalformed;
      return std::nullopt;
    case wire::Datagram::kSealed:          // only valid as the outer envelope
    case wire::Datagram::BODY_NOT_SET:
      return R::kMalformed;
  }
  return R::kMalformed;
}

std::optional<RejectReason> DecodeDatagram(std::string_view bytes, const SessionKey* key,
                                           Direction dir, DecodedDatagram* out) {
  if (bytes.size() > kMaxDatagramBytes) return R::kOversized;
  if (bytes.empty()) return R::kMalformed;
  // Hostile bytes must not reach the log: protobuf would print a line for
  // every string field with invalid UTF-8, letting anyone flood stderr.
  google::protobuf::LogSilencer silence;
  wire::Datagram outer;
  if (!outer.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) return R::kMalformed;
  out->sealed = false;
  out->seal_session_id = 0;
  out->seal_sequence = 0;
  out->unopened_hello_echo = 0;
  if (outer.body_case() != wire::Datagram::kSealed) {
    // With a key, every datagram must be sealed: a plaintext one is a peer
    // without the key (or a forgery). The exception is the one message
    // that must travel in clear.
    if (key != nullptr && !outer.has_key_mismatch()) {
      if (outer.has_hello() && dir == Direction::kSenderToReceiver && !ValidateMessage(outer)) {
        out->unopened_hello_echo = outer.hello().client_nonce();
      }
      return R::kAuthFailed;
    }
    if (auto why = ValidateMessage(outer)) return why;
    out->message = std::move(outer);
    return std::nullopt;
  }
  const wire::Sealed& s = outer.sealed();
  // A sealed handshake (session 0) we cannot open: a sender with another
  // passphrase, or with one while we have none. Only a sender's (a Hello)
  // can be told; the sequence is what it would recognise.
  const bool hello_dir = dir == Direction::kSenderToReceiver;
  if (key == nullptr) {
    if (hello_dir && s.session_id() == 0) out->unopened_hello_echo = s.sequence();
    return R::kAuthFailed;
  }
  if (s.ciphertext().size() < kAeadTagBytes) return R::kMalformed;
  auto plain = OpenBytes(*key, dir, s.session_id(), s.sequence(), s.ciphertext());
  if (!plain) {
    if (hello_dir && s.session_id() == 0) out->unopened_hello_echo = s.sequence();
    return R::kAuthFailed;
  }
  wire::Datagram inner;
  if (!inner.ParseFromString(*plain)) return R::kMalformed;
  if (inner.body_case() == wire::Datagram::kSealed) return R::kMalformed;
  // Handshake messages travel under session 0; everything else under its
  // session's id, carried once, in the authenticated envelope (v3): the
  // body leaves it out, or, if it has one, it must be the envelope's.
  const bool handshake = IsHandshake(inner);
  if (handshake != (s.session_id() == 0)) return R::kMalformed;
  if (!handshake) {
    const uint64_t inner_sid = InnerSessionId(inner);
    if (inner_sid != 0 && inner_sid != s.session_id()) return R::kMalformed;
    SetInnerSessionId(inner, s.session_id());
  }
  if (auto why = ValidateMessage(inner)) return why;
  out->sealed = true;
  out->seal_session_id = s.session_id();
  out->seal_sequence = s.sequence();
  out->message = std::move(inner);
  return std::nullopt;
}

std::string EncodeDatagram(const wire::Datagram& message, const SessionKey* key, Direction dir,
                           uint64_t seal_session_id, uint64_t seal_sequence) {
  if (key == nullptr) return message.SerializeAsString();
  std::string plain;
  if (seal_session_id != 0 && !IsHandshake(message)) {
    // The envelope carries the session id (v3); 9 bytes a packet saved.
    wire::Datagram body = message;
    SetInnerSessionId(body, 0);
    plain = body.SerializeAsString();
  } else {
    plain = message.SerializeAsString();
  }
  wire::Datagram outer;
  auto* s = outer.mutable_sealed();
  s->set_session_id(seal_session_id);
  s->set_sequence(seal_sequence);
  s->set_ciphertext(SealBytes(*key, dir, seal_session_id, seal_sequence, plain));
  return outer.SerializeAsString();
}

uint32_t NominalFrameIntervalUs(uint32_t frame_rate_millihz) {
  if (frame_rate_millihz == 0) return 0;
  return static_cast<uint32_t>((uint64_t{1'000'000'000} + frame_rate_millihz / 2) /
                               frame_rate_millihz);
}

EncodedBundle BundleFromPacket(const wire::FramePacket& p, uint32_t nominal_interval_us) {
  EncodedBundle b;
  b.first_frame = p.first_frame();
  b.frame_count = p.frame_count();
  b.capture_time_us = static_cast<Micros>(p.capture_time_us());
  b.frame_interval_us = p.frame_interval_us() != 0 ? p.frame_interval_us() : nominal_interval_us;
  b.starts_with_intra = p.starts_with_intra();
  b.payload = p.payload();
  return b;
}

void FillPacketFromBundle(const EncodedBundle& b, wire::FramePacket* p,
                          uint32_t nominal_interval_us) {
  p->set_first_frame(b.first_frame);
  p->set_frame_count(b.frame_count);
  p->set_capture_time_us(static_cast<uint64_t>(b.capture_time_us));
  p->set_frame_interval_us(b.frame_interval_us == nominal_interval_us ? 0 : b.frame_interval_us);
  p->set_starts_with_intra(b.starts_with_intra);
  p->set_payload(b.payload);
}

wire::Datagram FramePacketDatagram(const EncodedBundle& bundle, uint64_t session_id,
                                   uint32_t nominal_interval_us) {
  wire::Datagram d;
  auto* f = d.mutable_frames();
  f->set_session_id(session_id);
  FillPacketFromBundle(bundle, f, nominal_interval_us);
  return d;
}

Status ValidateBundle(const EncodedBundle& b) {
  if (b.frame_count == 0 || b.frame_count > kMaxFramesPerPacket) {
    return InvalidArgument("bundle frame_count " + std::to_string(b.frame_count) +
                           " outside 1.." + std::to_string(kMaxFramesPerPacket));
  }
  if (b.payload.empty() || b.payload.size() > kMaxPayloadBytes) {
    return InvalidArgument("bundle payload of " + std::to_string(b.payload.size()) +
                           " bytes outside 1.." + std::to_string(kMaxPayloadBytes));
  }
  if (b.frame_interval_us < kMinFrameIntervalUs || b.frame_interval_us > kMaxFrameIntervalUs) {
    return InvalidArgument("bundle frame_interval_us " + std::to_string(b.frame_interval_us) +
                           " out of range");
  }
  if (b.capture_time_us < 0 || static_cast<uint64_t>(b.capture_time_us) > kMaxWireTimeUs) {
    return InvalidArgument("bundle capture_time_us out of range");
  }
  return Status::Ok();
}

std::string SanitizeForLog(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) out += (c >= 0x20 && c < 0x7f) ? c : '?';
  return out;
}

}  // namespace mimic
