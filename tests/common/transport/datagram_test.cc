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
    ASSERT_FALSE(DecodeDatagram(d->SerializeAsString(), nullptr, Direction::kSenderToReceiver, &out));
    const EncodedBundle back = BundleFromPacket(out.message.frames(), NominalFrameIntervalUs(30000));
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

}  // namespace
}  // namespace mimic
