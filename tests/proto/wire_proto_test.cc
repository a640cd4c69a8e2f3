// The v1 wire schema: messages survive serialization, unknown or garbage
// bytes never parse into something that looks valid, and the encoded sizes
// stay inside the budget the low-bitrate mode depends on.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "common/motor/motor_set.h"
#include "proto/mimic/wire.pb.h"

namespace mimic {
namespace {

wire::Datagram MakeHello() {
  wire::Datagram d;
  auto* h = d.mutable_hello();
  h->set_protocol_version(wire::PROTOCOL_VERSION_1);
  h->set_muscle_set_id(MotorSetId());
  h->set_muscle_set_version(kMotorSetVersion);
  h->set_control_count(kNumControls);
  h->set_frame_rate_millihz(30000);
  h->set_client_nonce(0x0123456789abcdefULL);
  h->set_capabilities(wire::CAPABILITY_AEAD | wire::CAPABILITY_BUNDLING);
  h->set_peer_name("alice");
  return d;
}

TEST(WireProtoTest, HelloRoundTrips) {
  const wire::Datagram d = MakeHello();
  std::string bytes;
  ASSERT_TRUE(d.SerializeToString(&bytes));
  wire::Datagram back;
  ASSERT_TRUE(back.ParseFromString(bytes));
  ASSERT_EQ(back.body_case(), wire::Datagram::kHello);
  EXPECT_EQ(back.hello().muscle_set_id(), MotorSetId());
  EXPECT_EQ(back.hello().control_count(), static_cast<uint32_t>(kNumControls));
  EXPECT_EQ(back.hello().client_nonce(), 0x0123456789abcdefULL);
  EXPECT_EQ(back.hello().peer_name(), "alice");
  EXPECT_EQ(back.SerializeAsString(), bytes);
}

TEST(WireProtoTest, EveryBodyKindRoundTripsWithItsTag) {
  std::vector<wire::Datagram> all(7);
  all[0] = MakeHello();
  all[1].mutable_accept()->set_session_id(42);
  all[2].mutable_reject()->set_reason("muscle set mismatch");
  all[3].mutable_keepalive()->set_frames_lost(3);
  all[4].mutable_bye()->set_reason("user quit");
  all[5].mutable_frames()->set_payload(std::string("\x01\x02\x03", 3));
  all[6].mutable_sealed()->set_ciphertext(std::string(32, '\x7f'));
  for (const auto& d : all) {
    wire::Datagram back;
    ASSERT_TRUE(back.ParseFromString(d.SerializeAsString()));
    EXPECT_EQ(back.body_case(), d.body_case());
    EXPECT_EQ(back.SerializeAsString(), d.SerializeAsString());
  }
}

TEST(WireProtoTest, FramePacketHeaderStaysSmall) {
  // Low-bitrate mode sends ~3 packets a second: the header must stay a few
  // tens of bytes so the wire rate is dominated by the payload.
  wire::Datagram d;
  auto* f = d.mutable_frames();
  f->set_session_id(0xfedcba9876543210ULL);
  f->set_first_frame(1800000);
  f->set_frame_count(10);
  f->set_capture_time_us(86400ULL * 1000000ULL);
  f->set_frame_interval_us(33333);
  const size_t header = d.ByteSizeLong();
  EXPECT_LE(header, 40u);
}

TEST(WireProtoTest, EmptyDatagramHasNoBody) {
  wire::Datagram back;
  ASSERT_TRUE(back.ParseFromString(""));
  EXPECT_EQ(back.body_case(), wire::Datagram::BODY_NOT_SET);
}

TEST(WireProtoTest, TruncatedDatagramsNeverParseAsTheOriginal) {
  const std::string bytes = MakeHello().SerializeAsString();
  for (size_t n = 1; n < bytes.size(); ++n) {
    wire::Datagram back;
    if (back.ParseFromString(bytes.substr(0, n))) {
      EXPECT_NE(back.SerializeAsString(), bytes) << "prefix of " << n << " bytes";
    }
  }
}

TEST(WireProtoTest, RandomGarbageDoesNotCrashTheParser) {
  std::mt19937 rng(1);
  int parsed = 0;
  for (int i = 0; i < 20000; ++i) {
    std::string junk(rng() % 200, '\0');
    for (auto& ch : junk) ch = static_cast<char>(rng());
    wire::Datagram back;
    parsed += back.ParseFromString(junk) ? 1 : 0;
  }
  // Most garbage is rejected outright; what parses is still checked by the
  // transport's validator, which is tested with the transport.
  EXPECT_LT(parsed, 20000);
}

}  // namespace
}  // namespace mimic
