// Every received datagram is validated before use: these corrupt bytes and
// fields on purpose and check each is dropped under the right reason.
#include "common/transport/datagram.h"

#include <gtest/gtest.h>

#include <random>

#include "common/transport/wire_limits.h"

namespace mimic {
namespace {

wire::Datagram GoodFrames() {
  wire::Datagram d;
  auto* f = d.mutable_frames();
  f->set_session_id(0x1234);
  f->set_first_frame(100);
  f->set_frame_count(4);
  f->set_capture_time_us(5'000'000);
  f->set_frame_interval_us(33333);
  f->set_payload(std::string(40, 'p'));
  return d;
}

std::optional<RejectReason> Decode(const std::string& bytes, const SessionKey* key = nullptr) {
  DecodedDatagram out;
  return DecodeDatagram(bytes, key, Direction::kSenderToReceiver, &out);
}

TEST(DatagramTest, ValidFramePacketDecodes) {
  DecodedDatagram out;
  const std::string bytes = GoodFrames().SerializeAsString();
  ASSERT_FALSE(DecodeDatagram(bytes, nullptr, Direction::kSenderToReceiver, &out));
  EXPECT_EQ(out.message.frames().first_frame(), 100u);
  EXPECT_FALSE(out.sealed);
}

TEST(DatagramTest, EmptyTruncatedAndGarbageDatagramsAreMalformed) {
  EXPECT_EQ(Decode(""), RejectReason::kMalformed);
  const std::string good = GoodFrames().SerializeAsString();
  int malformed = 0;
  for (size_t n = 1; n < good.size(); ++n) {
    if (Decode(good.substr(0, n)).has_value()) ++malformed;
  }
  // Every strict prefix either fails to parse or fails validation (it lacks
  // the payload, which is the last field).
  EXPECT_EQ(malformed, static_cast<int>(good.size()) - 1);
  std::mt19937 rng(1);
  for (int i = 0; i < 500; ++i) {
    std::string junk(1 + rng() % 300, '\0');
    for (char& c : junk) c = static_cast<char>(rng());
    auto why = Decode(junk);
    // Random bytes practically never form a valid message.
    EXPECT_TRUE(why.has_value());
  }
}

TEST(DatagramTest, OversizedDatagramIsDroppedBeforeParsing) {
  EXPECT_EQ(Decode(std::string(kMaxDatagramBytes + 1, '\0')), RejectReason::kOversized);
  auto d = GoodFrames();
  d.mutable_frames()->set_payload(std::string(kMaxPayloadBytes + 1, 'p'));
  EXPECT_EQ(Decode(d.SerializeAsString()), RejectReason::kOversized);
  d = GoodFrames();
  d.mutable_frames()->set_frame_count(kMaxFramesPerPacket + 1);
  EXPECT_EQ(Decode(d.SerializeAsString()), RejectReason::kOversized);
}

TEST(DatagramTest, OutOfRangeFieldsAreMalformed) {
  auto check = [](auto mutate) {
    auto d = GoodFrames();
    mutate(d.mutable_frames());
    return Decode(d.SerializeAsString());
  };
  EXPECT_EQ(check([](auto* f) { f->set_frame_count(0); }), RejectReason::kMalformed);
  EXPECT_EQ(check([](auto* f) { f->set_session_id(0); }), RejectReason::kMalformed);
  EXPECT_EQ(check([](auto* f) { f->set_payload(""); }), RejectReason::kMalformed);
  EXPECT_EQ(check([](auto* f) { f->set_frame_interval_us(kMinFrameIntervalUs - 1); }),
            RejectReason::kMalformed);
  EXPECT_EQ(check([](auto* f) { f->set_frame_interval_us(kMaxFrameIntervalUs + 1); }),
            RejectReason::kMalformed);
  EXPECT_EQ(check([](auto* f) { f->set_capture_time_us(kMaxWireTimeUs + 1); }),
            RejectReason::kMalformed);
}

TEST(DatagramTest, HandshakeStringsAndCountsAreBounded) {
  wire::Datagram d;
  auto* h = d.mutable_hello();
  h->set_protocol_version(1);
  h->set_client_nonce(9);
  h->set_frame_rate_millihz(30000);
  h->set_peer_name(std::string(kMaxPeerNameBytes, 'n'));
  EXPECT_FALSE(Decode(d.SerializeAsString()));
  h->set_peer_name(std::string(kMaxPeerNameBytes + 1, 'n'));
  EXPECT_EQ(Decode(d.SerializeAsString()), RejectReason::kOversized);
  h->set_peer_name("ok");
  h->set_frame_rate_millihz(0);
  EXPECT_EQ(Decode(d.SerializeAsString()), RejectReason::kMalformed);
  h->set_frame_rate_millihz(30000);
  h->set_client_nonce(0);
  EXPECT_EQ(Decode(d.SerializeAsString()), RejectReason::kMalformed);
  wire::Datagram r;
  r.mutable_reject()->set_reason(std::string(kMaxReasonBytes + 1, 'r'));
  EXPECT_EQ(Decode(r.SerializeAsString()), RejectReason::kOversized);
  EXPECT_EQ(Decode(wire::Datagram().SerializeAsString()), RejectReason::kMalformed);
}

TEST(DatagramTest, WithAKeyPlaintextIsRefusedAndSealedMustVerify) {
  SessionKey key;
  key.bytes.fill(3);
  const auto d = GoodFrames();
  EXPECT_EQ(Decode(d.SerializeAsString(), &key), RejectReason::kAuthFailed);
  const std::string sealed = EncodeDatagram(d, &key, Direction::kSenderToReceiver, 0x1234, 5);
  EXPECT_LE(sealed.size(), kMaxDatagramBytes);
  DecodedDatagram out;
  ASSERT_FALSE(DecodeDatagram(sealed, &key, Direction::kSenderToReceiver, &out));
  EXPECT_TRUE(out.sealed);
  EXPECT_EQ(out.seal_sequence, 5u);
  EXPECT_EQ(out.message.frames().payload(), d.frames().payload());
  // Without a key we cannot check a sealed datagram: refused.
  EXPECT_EQ(Decode(sealed), RejectReason::kAuthFailed);
  // The envelope's session id must match the inner one.
  // (EncodeDatagram leaves the inner id out, v3; a peer may still send it.)
  wire::Datagram envelope;
  envelope.mutable_sealed()->set_session_id(0x9999);
  envelope.mutable_sealed()->set_sequence(5);
  envelope.mutable_sealed()->set_ciphertext(
      SealBytes(key, Direction::kSenderToReceiver, 0x9999, 5, d.SerializeAsString()));
  EXPECT_EQ(Decode(envelope.SerializeAsString(), &key), RejectReason::kMalformed);
  // Left out, the inner id is the envelope's.
  ASSERT_FALSE(DecodeDatagram(sealed, &key, Direction::kSenderToReceiver, &out));
  EXPECT_EQ(out.message.frames().session_id(), 0x1234u);
  // A Sealed inside a Sealed is refused.
  wire::Datagram nested;
  nested.mutable_sealed()->set_session_id(1);
  nested.mutable_sealed()->set_ciphertext(std::string(20, 'c'));
  EXPECT_EQ(Decode(EncodeDatagram(nested, &key, Direction::kSenderToReceiver, 1, 1), &key),
            RejectReason::kMalformed);
}

TEST(DatagramTest, LargestValidPacketFitsTheDatagramLimitEvenSealed) {
  auto d = GoodFrames();
  d.mutable_frames()->set_payload(std::string(kMaxPayloadBytes, 'p'));
  d.mutable_frames()->set_frame_count(kMaxFramesPerPacket);
  d.mutable_frames()->set_session_id(UINT64_MAX);
  d.mutable_frames()->set_capture_time_us(kMaxWireTimeUs);
  d.mutable_frames()->set_starts_with_intra(true);
  SessionKey key;
  const std::string sealed =
      EncodeDatagram(d, &key, Direction::kSenderToReceiver, UINT64_MAX, UINT64_MAX);
  EXPECT_LE(sealed.size(), kMaxDatagramBytes);
  EXPECT_FALSE(Decode(sealed, &key));
}

TEST(DatagramTest, AnIntervalAtTheHellosRateIsLeftOutAndFilledInAgain) {
  EXPECT_EQ(NominalFrameIntervalUs(30000), 33333u);
  EXPECT_EQ(NominalFrameIntervalUs(25000), 40000u);
  EXPECT_EQ(NominalFrameIntervalUs(29970), 33367u);  // 33366.7 rounded
  EncodedBundle b;
  b.first_frame = 7;
  b.frame_count = 10;
  b.capture_time_us = 1'000'000'000;
  b.frame_interval_us = 33333;
  b.payload = "xyz";
  const wire::Datagram nominal = FramePacketDatagram(b, 0x1234, NominalFrameIntervalUs(30000));
  EXPECT_EQ(nominal.frames().frame_interval_us(), 0u);
  const wire::Datagram other = FramePacketDatagram(b, 0x1234, NominalFrameIntervalUs(25000));
  EXPECT_EQ(other.frames().frame_interval_us(), 33333u);
  // Leaving it out is what the v2 change buys: the varint and its tag.
  EXPECT_EQ(other.ByteSizeLong() - nominal.ByteSizeLong(), 4u);
  for (const auto* d : {&nominal, &other}) {
    DecodedDatagram out;
    ASSERT_FALSE(
        DecodeDatagram(d->SerializeAsString(), nullptr, Direction::kSenderToReceiver, &out));
    const EncodedBundle back =
        BundleFromPacket(out.message.frames(), NominalFrameIntervalUs(30000));
    EXPECT_EQ(back.frame_interval_us, 33333u);
    EXPECT_EQ(back.first_frame, 7u);
    EXPECT_EQ(back.capture_time_us, b.capture_time_us);
    EXPECT_EQ(back.payload, b.payload);
  }
}

// Voice (issue 19): FramePacket.audio.
wire::Datagram WithAudio(wire::Datagram d) {
  auto* a = d.mutable_frames()->mutable_audio();
  a->set_first_frame(9);
  a->set_frame_count(2);
  a->set_time_offset_us(-1500);
  a->set_payload(std::string(14, 'a'));
  return d;
}

TEST(DatagramTest, AudioWithTheFaceOrAloneDecodes) {
  DecodedDatagram out;
  ASSERT_FALSE(DecodeDatagram(WithAudio(GoodFrames()).SerializeAsString(), nullptr,
                              Direction::kSenderToReceiver, &out));
  const EncodedAudio a = AudioFromPacket(out.message.frames());
  EXPECT_EQ(a.capture_time_us, 5'000'000 - 1500);
  EXPECT_EQ(a.frame_count, 2u);
  wire::Datagram alone = WithAudio(GoodFrames());
  auto* f = alone.mutable_frames();
  f->set_frame_count(0), f->clear_payload(), f->set_frame_interval_us(0);
  EXPECT_FALSE(Decode(alone.SerializeAsString()));
}

TEST(DatagramTest, BadAudioBlocksAreMalformedOrOversized) {
  auto with = [](auto edit) {
    wire::Datagram d = WithAudio(GoodFrames());
    edit(d.mutable_frames());
    return Decode(d.SerializeAsString());
  };
  EXPECT_EQ(with([](wire::FramePacket* f) { f->mutable_audio()->set_frame_count(0); }),
            RejectReason::kMalformed);
  EXPECT_EQ(with([](wire::FramePacket* f) { f->mutable_audio()->clear_payload(); }),
            RejectReason::kMalformed);
  EXPECT_EQ(with([](wire::FramePacket* f) {
              f->mutable_audio()->set_frame_count(kMaxAudioFramesPerBlock + 1);
            }),
            RejectReason::kOversized);
  EXPECT_EQ(with([](wire::FramePacket* f) {
              f->mutable_audio()->set_payload(std::string(kMaxAudioBlockBytes + 1, 'x'));
            }),
            RejectReason::kOversized);
  EXPECT_EQ(with([](wire::FramePacket* f) {
              f->mutable_audio()->set_time_offset_us(kMaxAudioOffsetUs + 1);
            }),
            RejectReason::kMalformed);
  EXPECT_EQ(with([](wire::FramePacket* f) {
              f->mutable_audio()->set_time_offset_us(-6'000'000);  // before time 0
            }),
            RejectReason::kMalformed);
  // Audio alone must carry nothing of a face bundle.
  EXPECT_EQ(with([](wire::FramePacket* f) { f->set_frame_count(0); }), RejectReason::kMalformed);
  EXPECT_EQ(with([](wire::FramePacket* f) {
              f->set_frame_count(0), f->clear_payload(), f->set_frame_interval_us(0);
              f->set_starts_with_intra(true);
            }),
            RejectReason::kMalformed);
  // No audio in a redundant copy.
  EXPECT_EQ(with([](wire::FramePacket* f) {
              wire::FramePacket* r = f->add_redundant();
              *r = WithAudio(GoodFrames()).frames();
              r->set_session_id(0);
            }),
            RejectReason::kMalformed);
  // No face frames and no audio: nothing.
  wire::Datagram empty = GoodFrames();
  empty.mutable_frames()->set_frame_count(0);
  empty.mutable_frames()->clear_payload();
  EXPECT_EQ(Decode(empty.SerializeAsString()), RejectReason::kMalformed);
}

// ---- Compact FramePacket (wire v5) ----

CompactContext Context(AudioMode mode = AudioMode::kCodec2_1300) {
  CompactContext c;
  c.session_id = 0x1234;
  c.audio_mode = mode;
  c.expected_sender_time_us = 5'000'000;
  return c;
}

// A face bundle, two earlier ones repeated and 80 ms of Codec2 1300.
wire::FramePacket FullPacket() {
  wire::FramePacket f = GoodFrames().frames();
  f.set_starts_with_intra(true);
  for (int i = 2; i >= 1; --i) {
    wire::FramePacket* r = f.add_redundant();
    r->set_first_frame(100 - 4 * i);
    r->set_frame_count(4);
    r->set_capture_time_us(5'000'000 - i * 133'000);
    r->set_payload(std::string(10 + i, 'r'));
  }
  f.mutable_audio()->set_first_frame(70'000);
  f.mutable_audio()->set_frame_count(2);
  f.mutable_audio()->set_time_offset_us(-12'000);
  f.mutable_audio()->set_payload(std::string(14, 'a'));
  return f;
}

TEST(CompactFramingTest, EveryFieldSurvivesAndTheSizeIsWhatThePartsSay) {
  const wire::FramePacket f = FullPacket();
  for (const bool keyed : {false, true}) {
    SessionKey key;
    CompactParts parts;
    const std::string bytes = EncodeFramePacket(f, keyed ? &key : nullptr, 0x1234, 9, &parts);
    ASSERT_TRUE(IsCompactFramePacket(bytes));
    EXPECT_EQ(static_cast<size_t>(parts.kind + parts.session + parts.seal_tag + parts.time +
                                  parts.face_header + parts.face_payload + parts.redundant_payload +
                                  parts.audio_header + parts.audio_payload),
              bytes.size());
    EXPECT_EQ(parts.session, keyed ? 1 : 8);
    DecodedDatagram out;
    CompactContext ctx = Context();
    ASSERT_FALSE(
        DecodeDatagram(bytes, keyed ? &key : nullptr, Direction::kSenderToReceiver, &out, &ctx));
    EXPECT_TRUE(out.compact);
    EXPECT_EQ(out.sealed, keyed);
    if (keyed) {
      EXPECT_EQ(out.seal_sequence, 9u);
    }
    const wire::FramePacket& g = out.message.frames();
    EXPECT_EQ(g.session_id(), 0x1234u);
    EXPECT_EQ(g.first_frame(), 100u);
    EXPECT_EQ(g.frame_count(), 4u);
    EXPECT_EQ(g.capture_time_us(), 5'000'000u);
    EXPECT_EQ(g.frame_interval_us(), 33333u);
    EXPECT_TRUE(g.starts_with_intra());
    EXPECT_EQ(g.payload(), f.payload());
    ASSERT_EQ(g.redundant_size(), 2);
    EXPECT_EQ(g.redundant(0).first_frame(), 92u);
    EXPECT_EQ(g.redundant(0).capture_time_us(), 4'734'000u);
    EXPECT_EQ(g.redundant(1).payload(), std::string(11, 'r'));
    EXPECT_EQ(g.audio().first_frame(), 70'000u);
    EXPECT_EQ(g.audio().frame_count(), 2u) << "counted from the length in the session's mode";
    EXPECT_EQ(g.audio().time_offset_us(), -12'000);
    EXPECT_EQ(g.audio().payload(), std::string(14, 'a'));
  }
}

TEST(CompactFramingTest, TimesAreMillisecondsExtendedAroundTheSendersClock) {
  wire::FramePacket f = GoodFrames().frames();
  f.set_capture_time_us(3'600'123'456);  // an hour of uptime: far past 2^16 ms
  const std::string bytes = EncodeFramePacket(f, nullptr, 0x1234, 1);
  for (const Micros expected : {3'600'000'000, 3'620'000'000, 3'580'000'000}) {
    CompactContext ctx = Context();
    ctx.expected_sender_time_us = expected;  // the receiver's estimate, ±20 s off
    DecodedDatagram out;
    ASSERT_FALSE(DecodeDatagram(bytes, nullptr, Direction::kSenderToReceiver, &out, &ctx));
    EXPECT_EQ(out.message.frames().capture_time_us(), 3'600'123'000u) << expected;
  }
  EXPECT_EQ(ExtendTruncated(65'530, 4, 16), 65'540);
  EXPECT_EQ(ExtendTruncated(65'540, 65'530, 16), 65'530);
  EXPECT_EQ(ExtendTruncated(10, 65'535, 16), -1);
}

TEST(CompactFramingTest, EveryTruncationAndAnyTrailingByteIsRefused) {
  const wire::FramePacket f = FullPacket();
  SessionKey key;
  for (const bool keyed : {false, true}) {
    const std::string bytes = EncodeFramePacket(f, keyed ? &key : nullptr, 0x1234, 3);
    CompactContext ctx = Context();
    // The audio block runs to the end, so a cut inside it can leave a
    // valid shorter block: only cuts that leave a partial Codec2 frame or
    // cut the face are sure to fail. Sealed, every cut fails the tag.
    for (size_t n = 1; n < bytes.size(); ++n) {
      DecodedDatagram out;
      const auto why = DecodeDatagram(bytes.substr(0, n), keyed ? &key : nullptr,
                                      Direction::kSenderToReceiver, &out, &ctx);
      const bool whole_frames_left = !keyed && (bytes.size() - n) % 7 == 0 && bytes.size() - n < 14;
      if (!whole_frames_left) {
        EXPECT_TRUE(why.has_value()) << "cut at " << n << " keyed " << keyed;
      }
    }
    DecodedDatagram out;
    EXPECT_TRUE(DecodeDatagram(bytes + "x", keyed ? &key : nullptr, Direction::kSenderToReceiver,
                               &out, &ctx)
                    .has_value());
  }
  // A face-only packet (v7): its bundle's payload runs to the end, so a cut
  // before the payload fails and one inside it (or an extra byte) reads as
  // the payload it leaves, byte for byte, for the codec to refuse
  // (MotorCodecTest.TrailingBytesAreRejected, and the truncations of
  // RecordingCodecTest).
  const wire::Datagram good = GoodFrames();
  const std::string face = EncodeFramePacket(good.frames(), nullptr, 0x1234, 1);
  const size_t payload_at = face.size() - good.frames().payload().size();
  CompactContext ctx = Context();
  for (size_t n = 1; n <= face.size() + 1; ++n) {
    if (n == face.size()) continue;
    DecodedDatagram out;
    const std::string cut = n < face.size() ? face.substr(0, n) : face + "x";
    const auto why = DecodeDatagram(cut, nullptr, Direction::kSenderToReceiver, &out, &ctx);
    if (n <= payload_at) {
      EXPECT_EQ(why, RejectReason::kMalformed) << n;
    } else {
      ASSERT_EQ(why, std::nullopt) << n;
      EXPECT_EQ(out.message.frames().payload(), cut.substr(payload_at)) << n;
    }
  }
}

TEST(CompactFramingTest, CorruptKindAndFieldsAreRefusedAndNothingCrashes) {
  const std::string good = EncodeFramePacket(FullPacket(), nullptr, 0x1234, 1);
  CompactContext ctx = Context();
  DecodedDatagram out;
  std::string b = good;
  b[0] = static_cast<char>(b[0] | 0x20);  // a repeat of the packet before: read as one
  ASSERT_EQ(DecodeDatagram(b, nullptr, Direction::kSenderToReceiver, &out, &ctx), std::nullopt);
  EXPECT_TRUE(out.message.frames().repeat());
  b = good;
  b[0] = 0x07 | 0x10 | 0x20;  // audio alone cannot be a repeat of face frames
  EXPECT_EQ(DecodeDatagram(b, nullptr, Direction::kSenderToReceiver, &out, &ctx),
            RejectReason::kMalformed);
  b = good;
  b[0] = 0x07 | 0x40;  // neither face nor audio, yet a repeated bundle
  EXPECT_EQ(DecodeDatagram(b, nullptr, Direction::kSenderToReceiver, &out, &ctx),
            RejectReason::kMalformed);
  b = good;
  b[1 + 8 + 2 + 1] = 0;  // the face's frame count 0 (after a one-byte frame number)
  EXPECT_EQ(DecodeDatagram(b, nullptr, Direction::kSenderToReceiver, &out, &ctx),
            RejectReason::kMalformed);
  // Only senders send FramePackets.
  EXPECT_EQ(DecodeDatagram(good, nullptr, Direction::kReceiverToSender, &out, &ctx),
            RejectReason::kMalformed);
  // Random bytes behind a compact kind byte: refused or valid, never a crash.
  std::mt19937 rng(7);
  for (int i = 0; i < 20000; ++i) {
    std::string r(1 + rng() % 40, '\0');
    for (char& c : r) c = static_cast<char>(rng());
    r[0] = static_cast<char>((r[0] & 0xf8) | 0x07);
    for (int k = 1; k <= 8 && k < static_cast<int>(r.size()); ++k)
      r[k] = good[k];  // the right session id, so the body is parsed
    DecodedDatagram o;
    if (!DecodeDatagram(r, nullptr, Direction::kSenderToReceiver, &o, &ctx)) {
      EXPECT_TRUE(o.message.has_frames());
    }
  }
}

TEST(CompactFramingTest, AnotherSessionIsNamedUnkeyedAndUnopenableSealed) {
  const wire::FramePacket f = GoodFrames().frames();
  DecodedDatagram out;
  // Unkeyed: the id is in the packet, so a receiver that restarted can
  // answer it with a Bye.
  const std::string plain = EncodeFramePacket(f, nullptr, 0xabcd, 1);
  EXPECT_EQ(DecodeDatagram(plain, nullptr, Direction::kSenderToReceiver, &out),
            RejectReason::kWrongSession);
  EXPECT_EQ(out.unknown_session_id, 0xabcdu);
  CompactContext ctx = Context();
  EXPECT_EQ(DecodeDatagram(plain, nullptr, Direction::kSenderToReceiver, &out, &ctx),
            RejectReason::kWrongSession);
  // Keyed: the tag opens only under the open session's id and the key.
  SessionKey key, other;
  other.bytes[0] = 1;
  const std::string sealed = EncodeFramePacket(f, &key, 0x1234, 5);
  ctx = Context();
  EXPECT_FALSE(DecodeDatagram(sealed, &key, Direction::kSenderToReceiver, &out, &ctx));
  EXPECT_EQ(DecodeDatagram(sealed, &other, Direction::kSenderToReceiver, &out, &ctx),
            RejectReason::kAuthFailed);
  ctx.session_id = 0x1235;
  EXPECT_EQ(DecodeDatagram(sealed, &key, Direction::kSenderToReceiver, &out, &ctx),
            RejectReason::kAuthFailed);
  // A key on one side only.
  ctx = Context();
  EXPECT_EQ(DecodeDatagram(sealed, nullptr, Direction::kSenderToReceiver, &out, &ctx),
            RejectReason::kAuthFailed);
  EXPECT_EQ(DecodeDatagram(plain, &key, Direction::kSenderToReceiver, &out, &ctx),
            RejectReason::kAuthFailed);
  // Every flipped bit of a sealed packet fails.
  for (size_t i = 1; i < sealed.size(); ++i) {
    std::string b = sealed;
    b[i] = static_cast<char>(b[i] ^ 0x01);
    EXPECT_TRUE(DecodeDatagram(b, &key, Direction::kSenderToReceiver, &out, &ctx).has_value()) << i;
  }
}

TEST(CompactFramingTest, AudioThatIsNotWholeFramesOfTheModeIsMalformed) {
  wire::FramePacket f = FullPacket();
  f.mutable_audio()->set_payload(std::string(13, 'a'));  // not whole 7-byte frames
  const std::string bytes = EncodeFramePacket(f, nullptr, 0x1234, 1);
  CompactContext ctx = Context();
  DecodedDatagram out;
  EXPECT_EQ(DecodeDatagram(bytes, nullptr, Direction::kSenderToReceiver, &out, &ctx),
            RejectReason::kMalformed);
  // Granted no audio, the block cannot be counted but the packet is read
  // (the session refuses the block and keeps the face).
  ctx.audio_mode = AudioMode::kNone;
  EXPECT_FALSE(DecodeDatagram(bytes, nullptr, Direction::kSenderToReceiver, &out, &ctx));
}

TEST(CompactFramingTest, ASharedFaceAndVoicePacketIsNineteenBytesOfFramingUnkeyed) {
  // The budget call's packet (docs/wire-format.md): a 2-frame face bundle
  // and 80 ms of Codec2 1300, the audio within 64 ms of the face.
  wire::FramePacket f;
  f.set_first_frame(1000);
  f.set_frame_count(2);
  f.set_capture_time_us(100'000'000);
  f.set_payload(std::string(10, 'p'));
  f.mutable_audio()->set_first_frame(800);
  f.mutable_audio()->set_frame_count(2);
  f.mutable_audio()->set_time_offset_us(-30'000);
  f.mutable_audio()->set_payload(std::string(14, 'a'));
  CompactParts parts;
  const std::string bytes = EncodeFramePacket(f, nullptr, 0x1234, 1, &parts);
  EXPECT_EQ(bytes.size() - 10 - 14, 1u + 8 + 2 + 4 + 3);
  EXPECT_EQ(parts.face_header, 4);
  EXPECT_EQ(parts.audio_header, 3);
  SessionKey key;
  const std::string sealed = EncodeFramePacket(f, &key, 0x1234, 1000, &parts);
  EXPECT_EQ(sealed.size() - 10 - 14, 1u + 2 + 16 + 1 + 2 + 4 + 3);
}

}  // namespace
}  // namespace mimic
