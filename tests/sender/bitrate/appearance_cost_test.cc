// The one-time appearance transfer's cost: one datagram a 1000-byte chunk,
// in the session's own encoding; sealing adds its tag to each; the offer
// adds its size and hash to each Hello.
#include "sender/bitrate/appearance_cost.h"

#include <gtest/gtest.h>

namespace mimic {
namespace {

TEST(AppearanceCostTest, ChunksAreCountedInTheSessionsOwnEncoding) {
  const std::vector<uint8_t> payload(2500, 0x5a);
  StatusOr<AppearanceCost> c = MeasureAppearanceCost(payload, 2000);
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_EQ(c->payload_bytes, 2500u);
  EXPECT_EQ(c->jpeg_bytes, 2000u);
  EXPECT_EQ(c->datagrams, 3u);
  // Each chunk pays its fields (session id, index, length): a few bytes.
  EXPECT_GT(c->datagram_bytes, 2500u);
  EXPECT_LT(c->datagram_bytes, 2500u + 3 * 24);
  // Sealed: the 16-byte tag and the envelope, less the inner session id.
  EXPECT_GT(c->sealed_datagram_bytes, c->datagram_bytes + 3 * 10);
  EXPECT_EQ(c->wire_bytes_ipv4, c->datagram_bytes + 3 * 28);
  EXPECT_EQ(c->sealed_wire_bytes_ipv4, c->sealed_datagram_bytes + 3 * 28);
  // The hash (32 bytes), the size and their tags.
  EXPECT_GE(c->hello_offer_bytes, 36u);
  EXPECT_LE(c->hello_offer_bytes, 40u);
}

TEST(AppearanceCostTest, APayloadTheTransferRefusesIsRefused) {
  EXPECT_FALSE(MeasureAppearanceCost({}, 0).ok());
  EXPECT_FALSE(MeasureAppearanceCost(std::vector<uint8_t>(64 * 1024 + 1), 0).ok());
}

}  // namespace
}  // namespace mimic
