#include "common/transport/datagram.h"

#include "common/transport/wire_limits.h"

#include <algorithm>

#include <google/protobuf/stubs/logging.h>

#include "common/audio/speech_codec.h"
#include "common/transport/blob_transfer.h"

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
  if (!TimeOk(h.send_time_us())) return R::kMalformed;
  if (h.has_appearance()) {
    const auto& o = h.appearance();
    if (o.size() == 0 || o.size() > kMaxBlobBytes) return R::kOversized;
    if (o.hash().size() != kBlobHashBytes) return R::kMalformed;
  }
  return std::nullopt;
}

std::optional<R> ValidateAppearanceState(const wire::AppearanceState& s) {
  if (!s.hash().empty() && s.hash().size() != kBlobHashBytes) return R::kMalformed;
  if (static_cast<size_t>(s.held_size()) > kMaxBlobBitmapWords) return R::kOversized;
  return std::nullopt;
}

// The session id a session message carries in its body (0 for handshake
// messages), and a way to set it.
uint64_t InnerSessionId(const wire::Datagram& d) {
  if (d.has_keepalive()) return d.keepalive().session_id();
  if (d.has_bye()) return d.bye().session_id();
  if (d.has_frames()) return d.frames().session_id();
  if (d.has_appearance_chunk()) return d.appearance_chunk().session_id();
  return 0;
}

void SetInnerSessionId(wire::Datagram& d, uint64_t sid) {
  if (d.has_keepalive()) d.mutable_keepalive()->set_session_id(sid);
  if (d.has_bye()) d.mutable_bye()->set_session_id(sid);
  if (d.has_frames()) d.mutable_frames()->set_session_id(sid);
  if (d.has_appearance_chunk()) d.mutable_appearance_chunk()->set_session_id(sid);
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
  if (redundant && (f.has_audio() || f.repeat())) return R::kMalformed;
  if (audio_only && f.repeat()) return R::kMalformed;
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

// ---- Compact FramePacket (v5; docs/wire-format.md) ----------------------
//
//   unkeyed  kind(1) | session id (8, LE) | body
//   keyed    0x07(1) | sequence (varint) | AEAD(kind | body) with its tag
//   kind     bits 0-2 111, bit 3 face bundle, bit 4 audio, bit 5 a repeat
//            of the packet before (only with a face bundle),
//            bits 6-7 redundant bundles (0-3)
//   body     time u16 (ms mod 2^16: the face's first frame, else the audio's)
//            [bundle] [redundant bundle x n, oldest first] [audio]
//   bundle   first_frame varint (redundant: the main bundle's minus its
//            own, zigzag) | count byte (bits 0-4 frames, bit 5 interval
//            follows, bit 6 starts with intra, bit 7 0) | [interval varint
//            us] | [redundant: time offset, zigzag varint ms] | [length
//            varint: not in the last bundle of a packet without audio
//            (v7), whose payload is the rest] | payload
//   audio    first_frame varint | [with a bundle: time offset, zigzag
//            varint ms] | payload: the rest
// Frame numbers are whole (not truncated): extending them around what a
// session saw would let one injected packet move where later ones land.
constexpr uint8_t kCompactMarker = 0x07;
constexpr uint8_t kKindFace = 1 << 3, kKindAudio = 1 << 4, kKindRepeat = 1 << 5;
constexpr int kKindRedundantShift = 6;
constexpr uint8_t kCountMask = 0x1f, kCountInterval = 1 << 5, kCountIntra = 1 << 6,
                  kCountReserved = 1 << 7;
constexpr size_t kSessionIdBytes = 8;

void PutU16(std::string* out, uint64_t v) {
  out->push_back(static_cast<char>(v & 0xff));
  out->push_back(static_cast<char>((v >> 8) & 0xff));
}

void PutVarint(std::string* out, uint64_t v) {
  while (v >= 0x80) {
    out->push_back(static_cast<char>((v & 0x7f) | 0x80));
    v >>= 7;
  }
  out->push_back(static_cast<char>(v));
}

uint64_t ZigZag64(int64_t v) {
  return (static_cast<uint64_t>(v) << 1) ^ static_cast<uint64_t>(v >> 63);
}
int64_t UnZigZag64(uint64_t v) {
  return static_cast<int64_t>(v >> 1) ^ -static_cast<int64_t>(v & 1);
}

// Milliseconds of a validated (non-negative) wire time.
int64_t Ms(uint64_t us) { return static_cast<int64_t>(us / 1000); }

// Reads checked fields off the front of a byte string; any read past the
// end (or a varint longer than 10 bytes) sets !ok and returns 0.
struct Reader {
  std::string_view in;
  bool ok = true;
  size_t left() const { return in.size(); }
  uint8_t U8() {
    if (in.empty()) return ok = false, 0;
    const uint8_t v = static_cast<uint8_t>(in[0]);
    in.remove_prefix(1);
    return v;
  }
  uint64_t U16() {
    const uint64_t lo = U8();
    return lo | uint64_t{U8()} << 8;
  }
  uint64_t Varint() {
    uint64_t v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      const uint8_t b = U8();
      if (!ok) return 0;
      if (shift == 63 && b > 1) break;
      v |= uint64_t{b & 0x7fu} << shift;
      if (!(b & 0x80)) return v;
    }
    return ok = false, 0;
  }
  std::string_view Bytes(uint64_t n) {
    if (n > in.size()) return ok = false, std::string_view();
    std::string_view v = in.substr(0, n);
    in.remove_prefix(n);
    return v;
  }
};

// `last`: the body's last block (no bundle or audio after it), whose
// payload runs to the end, so its length is not sent (v7: a byte of the
// 43 a low-bitrate packet costs).
void PutBundle(const wire::FramePacket& b, int64_t packet_ms, const wire::FramePacket* main,
               bool last, std::string* out, CompactParts* parts) {
  const bool redundant = main != nullptr;
  const size_t start = out->size();
  if (redundant) {
    PutVarint(out, ZigZag64(static_cast<int64_t>(main->first_frame()) - b.first_frame()));
  } else {
    PutVarint(out, b.first_frame());
  }
  uint8_t count = static_cast<uint8_t>(b.frame_count() & kCountMask);
  if (b.frame_interval_us() != 0) count |= kCountInterval;
  if (b.starts_with_intra()) count |= kCountIntra;
  out->push_back(static_cast<char>(count));
  if (b.frame_interval_us() != 0) PutVarint(out, b.frame_interval_us());
  if (redundant) PutVarint(out, ZigZag64(Ms(b.capture_time_us()) - packet_ms));
  if (!last) {
    const size_t before = out->size();
    PutVarint(out, b.payload().size());
    if (parts) parts->payload_length += static_cast<int>(out->size() - before);
  }
  if (parts) parts->face_header += static_cast<int>(out->size() - start);
  out->append(b.payload());
  if (parts) (redundant ? parts->redundant_payload : parts->face_payload) += b.payload().size();
}

// A bundle of a compact body into `f` (`main` set: a repeated one, with
// its frame number and time relative to the main bundle's).
bool ReadBundle(Reader& r, int64_t packet_ms, const wire::FramePacket* main, bool last,
                wire::FramePacket* f) {
  const bool redundant = main != nullptr;
  const uint64_t number = r.Varint();
  const uint8_t count = r.U8();
  if (!r.ok || (count & kCountReserved) || (count & kCountMask) == 0) return false;
  if (redundant) {
    // Modulo 2^32, as frame numbers wrap.
    f->set_first_frame(main->first_frame() - static_cast<uint32_t>(UnZigZag64(number)));
  } else {
    if (number > UINT32_MAX) return false;
    f->set_first_frame(static_cast<uint32_t>(number));
  }
  f->set_frame_count(count & kCountMask);
  f->set_starts_with_intra(count & kCountIntra);
  if (count & kCountInterval) {
    const uint64_t interval = r.Varint();
    if (!r.ok || interval == 0 || interval > UINT32_MAX) return false;
    f->set_frame_interval_us(static_cast<uint32_t>(interval));
  }
  int64_t ms = packet_ms;
  if (redundant) {
    const int64_t off = UnZigZag64(r.Varint());
    if (!r.ok || off < -kMaxAudioOffsetUs / 1000 || off > kMaxAudioOffsetUs / 1000) return false;
    ms += off;
  }
  if (ms < 0) return false;
  f->set_capture_time_us(static_cast<uint64_t>(ms) * 1000);
  const uint64_t len = last ? r.left() : r.Varint();
  if (!r.ok || len > kMaxPayloadBytes) return false;
  f->set_payload(std::string(r.Bytes(len)));
  return r.ok;
}

// The body of a compact packet (after the kind byte and the session id or
// seal) into a FramePacket; nullopt when it does not parse.
std::optional<R> ReadCompactBody(uint8_t kind, std::string_view body, const CompactContext& ctx,
                                 wire::FramePacket* f) {
  if ((kind & 0x07) != kCompactMarker) return R::kMalformed;
  const bool face = kind & kKindFace, audio = kind & kKindAudio;
  const int redundant = kind >> kKindRedundantShift;
  if (!face && (!audio || redundant > 0 || (kind & kKindRepeat))) return R::kMalformed;
  if (kind & kKindRepeat) f->set_repeat(true);
  Reader r{body};
  const uint64_t low_ms = r.U16();
  if (!r.ok) return R::kMalformed;
  const int64_t packet_ms = ExtendTruncated(ctx.expected_sender_time_us / 1000, low_ms, 16);
  if (packet_ms < 0) return R::kMalformed;
  f->set_capture_time_us(static_cast<uint64_t>(packet_ms) * 1000);
  if (face) {
    if (!ReadBundle(r, packet_ms, nullptr, !audio && redundant == 0, f)) return R::kMalformed;
    for (int i = 0; i < redundant; ++i) {
      if (!ReadBundle(r, packet_ms, f, !audio && i == redundant - 1, f->add_redundant()))
        return R::kMalformed;
    }
  }
  if (audio) {
    const uint64_t number = r.Varint();
    const int64_t off = face ? UnZigZag64(r.Varint()) : 0;
    if (!r.ok || number > UINT32_MAX || off < -kMaxAudioOffsetUs / 1000 ||
        off > kMaxAudioOffsetUs / 1000)
      return R::kMalformed;
    const std::string_view payload = r.Bytes(r.left());
    if (payload.empty()) return R::kMalformed;
    if (payload.size() > kMaxAudioBlockBytes) return R::kOversized;
    // A session granted no audio cannot count the frames; it refuses the
    // block anyway (receiver_session.cc), the face beside it still used.
    uint32_t frames = 1;
    if (ctx.audio_mode != AudioMode::kNone) {
      auto n = CountAudioFrames(ctx.audio_mode, payload);
      if (!n.ok()) return R::kMalformed;
      frames = *n;
    }
    auto* a = f->mutable_audio();
    a->set_first_frame(static_cast<uint32_t>(number));
    a->set_frame_count(frames);
    a->set_time_offset_us(off * 1000);
    a->set_payload(std::string(payload));
  }
  if (r.left() != 0) return R::kMalformed;
  return std::nullopt;
}

std::optional<R> DecodeCompact(std::string_view bytes, const SessionKey* key, Direction dir,
                               DecodedDatagram* out, const CompactContext* ctx) {
  // Only a sender sends FramePackets.
  if (dir != Direction::kSenderToReceiver) return R::kMalformed;
  const uint8_t first = static_cast<uint8_t>(bytes[0]);
  uint8_t kind;
  std::string body_bytes;
  std::string_view body;
  if (key == nullptr) {
    if (first == kCompactMarker) return R::kAuthFailed;  // sealed; we have no key
    if (bytes.size() < 1 + kSessionIdBytes) return R::kMalformed;
    uint64_t sid = 0;
    for (size_t i = 0; i < kSessionIdBytes; ++i)
      sid |= uint64_t{static_cast<uint8_t>(bytes[1 + i])} << (8 * i);
    if (sid == 0) return R::kMalformed;
    if (ctx == nullptr || ctx->session_id != sid) {
      out->unknown_session_id = sid;
      return R::kWrongSession;
    }
    kind = first;
    body = bytes.substr(1 + kSessionIdBytes);
  } else {
    if (first != kCompactMarker) return R::kAuthFailed;  // in clear while we have a key
    Reader r{bytes.substr(1)};
    const uint64_t sequence = r.Varint();
    if (!r.ok || sequence == 0) return R::kMalformed;
    if (r.left() < kAeadTagBytes + 1) return R::kMalformed;
    // The session is implicit: only the open one's id opens the tag.
    if (ctx == nullptr || ctx->session_id == 0) return R::kWrongSession;
    auto plain = OpenBytes(*key, dir, ctx->session_id, sequence, r.in);
    if (!plain) return R::kAuthFailed;
    body_bytes = std::move(*plain);
    kind = static_cast<uint8_t>(body_bytes[0]);
    body = std::string_view(body_bytes).substr(1);
    out->sealed = true;
    out->seal_session_id = ctx->session_id;
    out->seal_sequence = sequence;
  }
  wire::Datagram d;
  wire::FramePacket* f = d.mutable_frames();
  if (auto why = ReadCompactBody(kind, body, *ctx, f)) return why;
  f->set_session_id(ctx->session_id);
  if (auto why = ValidateMessage(d)) return why;
  out->compact = true;
  out->message = std::move(d);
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
      if (a.has_appearance()) return ValidateAppearanceState(a.appearance());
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
      if (k.has_appearance()) return ValidateAppearanceState(k.appearance());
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
    case wire::Datagram::kAppearanceChunk: {
      const auto& c = d.appearance_chunk();
      if (c.session_id() == 0) return R::kMalformed;
      if (c.data().size() > kBlobChunkBytes) return R::kOversized;
      if (c.data().empty() || c.index() >= kMaxBlobChunks) return R::kMalformed;
      return std::nullopt;
    }
    case wire::Datagram::kSealed:  // only valid as the outer envelope
    case wire::Datagram::BODY_NOT_SET:
      return R::kMalformed;
  }
  return R::kMalformed;
}

bool IsCompactFramePacket(std::string_view bytes) {
  return !bytes.empty() && (static_cast<uint8_t>(bytes[0]) & 0x07) == kCompactMarker;
}

int64_t ExtendTruncated(int64_t reference, uint64_t low, int bits) {
  const int64_t m = int64_t{1} << bits;
  int64_t v = (reference & ~(m - 1)) | static_cast<int64_t>(low & static_cast<uint64_t>(m - 1));
  if (v - reference > m / 2)
    v -= m;
  else if (reference - v > m / 2)
    v += m;
  return v;
}

std::string EncodeFramePacket(const wire::FramePacket& p, const SessionKey* key,
                              uint64_t session_id, uint64_t sequence, CompactParts* parts) {
  if (parts) *parts = CompactParts{};
  const bool face = p.frame_count() > 0;
  uint8_t kind = kCompactMarker;
  if (face) kind |= kKindFace;
  if (p.has_audio()) kind |= kKindAudio;
  if (face && p.repeat()) kind |= kKindRepeat;
  kind |= static_cast<uint8_t>(std::min(p.redundant_size(), kMaxRedundantBundles)
                               << kKindRedundantShift);
  std::string body;
  const int64_t packet_ms = Ms(p.capture_time_us());
  PutU16(&body, static_cast<uint64_t>(packet_ms));
  if (parts) parts->time = 2;
  if (face) {
    const int redundant = std::min(p.redundant_size(), kMaxRedundantBundles);
    PutBundle(p, packet_ms, nullptr, !p.has_audio() && redundant == 0, &body, parts);
    for (int i = 0; i < redundant; ++i)
      PutBundle(p.redundant(i), packet_ms, &p, !p.has_audio() && i == redundant - 1, &body, parts);
  }
  if (p.has_audio()) {
    const size_t start = body.size();
    PutVarint(&body, p.audio().first_frame());
    if (face) {
      const int64_t audio_ms = Ms(static_cast<uint64_t>(static_cast<int64_t>(p.capture_time_us()) +
                                                        p.audio().time_offset_us()));
      PutVarint(&body, ZigZag64(audio_ms - packet_ms));
    }
    if (parts) parts->audio_header = static_cast<int>(body.size() - start);
    body += p.audio().payload();
    if (parts) parts->audio_payload = static_cast<int>(p.audio().payload().size());
  }
  std::string out;
  if (key == nullptr) {
    out.push_back(static_cast<char>(kind));
    for (size_t i = 0; i < kSessionIdBytes; ++i)
      out.push_back(static_cast<char>((session_id >> (8 * i)) & 0xff));
    if (parts) parts->kind = 1, parts->session = static_cast<int>(kSessionIdBytes);
    out += body;
    return out;
  }
  out.push_back(static_cast<char>(kCompactMarker));
  PutVarint(&out, sequence);
  if (parts) parts->kind = 2, parts->session = static_cast<int>(out.size() - 1);
  std::string plain(1, static_cast<char>(kind));
  plain += body;
  out += SealBytes(*key, Direction::kSenderToReceiver, session_id, sequence, plain);
  if (parts) parts->seal_tag = static_cast<int>(kAeadTagBytes);
  return out;
}

std::optional<RejectReason> DecodeDatagram(std::string_view bytes, const SessionKey* key,
                                           Direction dir, DecodedDatagram* out,
                                           const CompactContext* compact) {
  if (bytes.size() > kMaxDatagramBytes) return R::kOversized;
  if (bytes.empty()) return R::kMalformed;
  out->sealed = false;
  out->seal_session_id = 0;
  out->seal_sequence = 0;
  out->unopened_hello_echo = 0;
  out->compact = false;
  out->unknown_session_id = 0;
  if (IsCompactFramePacket(bytes)) return DecodeCompact(bytes, key, dir, out, compact);
  // Hostile bytes must not reach the log: protobuf would print a line for
  // every string field with invalid UTF-8, letting anyone flood stderr.
  google::protobuf::LogSilencer silence;
  wire::Datagram outer;
  if (!outer.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) return R::kMalformed;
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
    return InvalidArgument("bundle frame_count " + std::to_string(b.frame_count) + " outside 1.." +
                           std::to_string(kMaxFramesPerPacket));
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
