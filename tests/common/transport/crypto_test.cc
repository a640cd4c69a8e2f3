#include "common/transport/crypto.h"

#include <gtest/gtest.h>

namespace mimic {
namespace {

TEST(CryptoTest, KeyDerivationIsDeterministicAndPassphraseSpecific) {
  auto a = DeriveSessionKey("open sesame");
  auto b = DeriveSessionKey("open sesame");
  auto c = DeriveSessionKey("open sesame!");
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_EQ(a->bytes, b->bytes);
  EXPECT_NE(a->bytes, c->bytes);
  EXPECT_FALSE(DeriveSessionKey("").ok());
}

TEST(CryptoTest, SealOpenRoundTripAndEveryBindingIsChecked) {
  SessionKey k;
  k.bytes.fill(7);
  const std::string sealed = SealBytes(k, Direction::kSenderToReceiver, 11, 22, "hello face");
  EXPECT_EQ(sealed.size(), 10u + 16u);
  EXPECT_EQ(*OpenBytes(k, Direction::kSenderToReceiver, 11, 22, sealed), "hello face");
  EXPECT_FALSE(OpenBytes(k, Direction::kReceiverToSender, 11, 22, sealed));
  EXPECT_FALSE(OpenBytes(k, Direction::kSenderToReceiver, 12, 22, sealed));
  EXPECT_FALSE(OpenBytes(k, Direction::kSenderToReceiver, 11, 23, sealed));
  for (size_t i = 0; i < sealed.size(); ++i) {
    std::string bad = sealed;
    bad[i] ^= 0x80;
    EXPECT_FALSE(OpenBytes(k, Direction::kSenderToReceiver, 11, 22, bad)) << i;
  }
  EXPECT_FALSE(OpenBytes(k, Direction::kSenderToReceiver, 11, 22, sealed.substr(0, 15)));
  SessionKey other = k;
  other.bytes[0] ^= 1;
  EXPECT_FALSE(OpenBytes(other, Direction::kSenderToReceiver, 11, 22, sealed));
}

TEST(ReplayWindowTest, AcceptsNewAndReorderedRejectsSeenAndTooOld) {
  ReplayWindow w;
  EXPECT_TRUE(w.Check(5));
  w.Mark(5);
  EXPECT_FALSE(w.Check(5));
  EXPECT_TRUE(w.Check(3));  // reordered, inside the window
  w.Mark(3);
  EXPECT_FALSE(w.Check(3));
  w.Mark(200);
  EXPECT_FALSE(w.Check(5));   // 195 behind: outside a 128 window
  EXPECT_TRUE(w.Check(100));  // 100 behind, unseen
  EXPECT_TRUE(w.Check(73));   // 127 behind
  EXPECT_FALSE(w.Check(72));  // 128 behind
  w.Mark(100);
  EXPECT_FALSE(w.Check(100));
  w.Mark(201);
  EXPECT_FALSE(w.Check(200));
  EXPECT_FALSE(w.Check(100));
  EXPECT_TRUE(w.Check(199));
  w.Mark(100000);
  EXPECT_FALSE(w.Check(201));
  EXPECT_TRUE(w.Check(99999));
}

TEST(ReplayWindowTest, EverySequenceOnceInAnyOrderWithinTheWindow) {
  ReplayWindow w;
  // Blocks of 64 delivered reversed: all accepted once, none twice.
  for (uint64_t block = 0; block < 10; ++block) {
    for (int i = 63; i >= 0; --i) {
      const uint64_t s = block * 64 + static_cast<uint64_t>(i) + 1;
      ASSERT_TRUE(w.Check(s)) << s;
      w.Mark(s);
      ASSERT_FALSE(w.Check(s)) << s;
    }
  }
}

}  // namespace
}  // namespace mimic
