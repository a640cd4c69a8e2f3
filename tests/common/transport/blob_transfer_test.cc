// BlobTransfer: a one-time payload sent in chunks beside the stream,
// acknowledged, resent when lost, checked against its hash, and cached.
#include "common/transport/blob_transfer.h"

#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

namespace mimic {
namespace {

std::vector<uint8_t> Bytes(size_t n, uint32_t seed = 1) {
  std::mt19937 rng(seed);
  std::vector<uint8_t> v(n);
  for (auto& b : v) b = static_cast<uint8_t>(rng());
  return v;
}

// Runs sender → receiver over a link that drops chunks and acks with
// probability `loss`, one round (up to `budget` chunks, one ack) every
// 33 ms; returns the rounds it took, or -1 after `max_rounds`.
int Transfer(BlobSender* tx, BlobReceiver* rx, double loss, int budget, int max_rounds,
             uint32_t seed = 7) {
  std::mt19937 rng(seed);
  std::bernoulli_distribution lost(loss);
  EXPECT_TRUE(rx->Offer(tx->offer()).ok());
  for (int round = 0; round < max_rounds; ++round) {
    const Micros now = round * 33'000;
    for (const BlobChunk& c : tx->Due(now, budget)) {
      if (!lost(rng)) rx->OnChunk(c);
    }
    if (!lost(rng)) tx->OnAck(rx->Held());
    if (tx->complete()) return round + 1;
  }
  return -1;
}

TEST(BlobTransferTest, APayloadArrivesWholeAndIsAcknowledged) {
  const std::vector<uint8_t> bytes = Bytes(24 * 1024 + 17);
  StatusOr<BlobSender> tx = BlobSender::Create(bytes);
  ASSERT_TRUE(tx.ok());
  EXPECT_EQ(tx->offer().chunk_count(), 25u);
  BlobReceiver rx;
  EXPECT_GT(Transfer(&*tx, &rx, 0.0, 4, 100), 0);
  ASSERT_TRUE(rx.payload().has_value());
  EXPECT_EQ(*rx.payload(), bytes);
  EXPECT_EQ(tx->chunks_sent(), 25);  // nothing resent on a clean link
}

TEST(BlobTransferTest, LostChunksAndAcksAreResentUntilComplete) {
  const std::vector<uint8_t> bytes = Bytes(20000);
  StatusOr<BlobSender> tx = BlobSender::Create(bytes);
  ASSERT_TRUE(tx.ok());
  BlobReceiver rx;
  const int rounds = Transfer(&*tx, &rx, 0.3, 4, 300);
  ASSERT_GT(rounds, 0);
  ASSERT_TRUE(rx.payload().has_value());
  EXPECT_EQ(*rx.payload(), bytes);
  EXPECT_GT(tx->chunks_sent(), 20);
}

TEST(BlobTransferTest, AnInterruptedTransferResumesWithTheSameOffer) {
  const std::vector<uint8_t> bytes = Bytes(10000);
  StatusOr<BlobSender> first = BlobSender::Create(bytes);
  ASSERT_TRUE(first.ok());
  BlobReceiver rx;
  ASSERT_TRUE(rx.Offer(first->offer()).ok());
  for (const BlobChunk& c : first->Due(0, 6)) rx.OnChunk(c);  // then the sender stops
  EXPECT_EQ(rx.stats().chunks, 6);
  // A restarted sender offers the same payload: the receiver keeps its six
  // chunks, and after the first ack only the missing four are sent.
  StatusOr<BlobSender> again = BlobSender::Create(bytes);
  ASSERT_TRUE(again.ok());
  ASSERT_TRUE(rx.Offer(again->offer()).ok());
  again->OnAck(rx.Held());
  const std::vector<BlobChunk> rest = again->Due(0, 100);
  EXPECT_EQ(rest.size(), 4u);
  for (const BlobChunk& c : rest) rx.OnChunk(c);
  ASSERT_TRUE(rx.payload().has_value());
  EXPECT_EQ(*rx.payload(), bytes);
}

TEST(BlobTransferTest, ATamperedChunkFailsTheHashAndNothingIsKept) {
  const std::vector<uint8_t> bytes = Bytes(3000);
  StatusOr<BlobSender> tx = BlobSender::Create(bytes);
  ASSERT_TRUE(tx.ok());
  BlobReceiver rx;
  ASSERT_TRUE(rx.Offer(tx->offer()).ok());
  std::vector<BlobChunk> chunks = tx->Due(0, 10);
  ASSERT_EQ(chunks.size(), 3u);
  chunks[1].bytes[5] ^= 0x40;
  for (const BlobChunk& c : chunks) rx.OnChunk(c);
  EXPECT_FALSE(rx.payload().has_value());
  EXPECT_EQ(rx.stats().hash_failures, 1);
  EXPECT_EQ(rx.Held(), ChunkBitmap{0});  // starts over
}

TEST(BlobTransferTest, OffersAndChunksOutsideTheLimitsAreRefused) {
  EXPECT_FALSE(BlobSender::Create({}).ok());
  EXPECT_FALSE(BlobSender::Create(Bytes(kMaxBlobBytes + 1)).ok());
  BlobReceiver rx;
  BlobOffer huge;
  huge.size = static_cast<uint32_t>(kMaxBlobBytes + 1);
  EXPECT_FALSE(rx.Offer(huge).ok());
  EXPECT_FALSE(rx.active());
  EXPECT_FALSE(rx.OnChunk({0, Bytes(10)}));  // no offer
  StatusOr<BlobSender> tx = BlobSender::Create(Bytes(1500));
  ASSERT_TRUE(tx.ok());
  ASSERT_TRUE(rx.Offer(tx->offer()).ok());
  EXPECT_FALSE(rx.OnChunk({2, Bytes(500)}));   // past the last chunk
  EXPECT_FALSE(rx.OnChunk({0, Bytes(999)}));   // a full chunk is 1000 bytes
  EXPECT_FALSE(rx.OnChunk({1, Bytes(1000)}));  // the last is 500
  EXPECT_EQ(rx.stats().refused, 4);
}

TEST(BlobTransferTest, TheCacheReturnsAPayloadByItsHashAndIgnoresACorruptFile) {
  const std::string dir = testing::TempDir() + "/blob_cache_test";
  std::filesystem::remove_all(dir);
  const BlobCache cache(dir);
  const std::vector<uint8_t> bytes = Bytes(5000);
  const BlobHash hash = HashBlob(bytes);
  EXPECT_FALSE(cache.Load(hash).has_value());
  ASSERT_TRUE(cache.Store(bytes).ok());
  ASSERT_TRUE(cache.Load(hash).has_value());
  EXPECT_EQ(*cache.Load(hash), bytes);
  {
    std::fstream f(dir + "/" + HexOf(hash), std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(100);
    f.put('\x55');
  }
  EXPECT_FALSE(cache.Load(hash).has_value());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace mimic
