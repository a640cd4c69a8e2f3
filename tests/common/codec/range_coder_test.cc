#include "common/codec/range_coder.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace mimic {
namespace {

struct Symbol {
  int model;
  int bit;
  bool bypass;
  uint32_t value;
  int bits;
};

std::vector<Symbol> RandomSymbols(uint64_t seed, int count, double p_one) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Symbol> s;
  for (int i = 0; i < count; ++i) {
    Symbol sym{};
    sym.model = static_cast<int>(rng() % 8);
    sym.bypass = rng() % 10 == 0;
    sym.bit = u(rng) < p_one ? 1 : 0;
    sym.bits = 1 + static_cast<int>(rng() % 24);
    sym.value = static_cast<uint32_t>(rng()) & ((1u << sym.bits) - 1);
    s.push_back(sym);
  }
  return s;
}

TEST(RangeCoderTest, DecodesWhatWasEncodedAndConsumesExactlyTheStream) {
  for (uint64_t seed = 1; seed <= 200; ++seed) {
    const double p_one = (seed % 10) / 10.0;
    const auto symbols = RandomSymbols(seed, static_cast<int>(seed * 7 % 500), p_one);
    RangeEncoder enc;
    std::vector<BitModel> em(8);
    for (const auto& s : symbols) {
      if (s.bypass) {
        enc.EncodeBypass(s.value, s.bits);
      } else {
        enc.EncodeBit(em[s.model], s.bit);
      }
    }
    const std::string bytes = enc.Finish();
    RangeDecoder dec(bytes);
    std::vector<BitModel> dm(8);
    for (const auto& s : symbols) {
      if (s.bypass) {
        ASSERT_EQ(dec.DecodeBypass(s.bits), s.value) << "seed " << seed;
      } else {
        ASSERT_EQ(dec.DecodeBit(dm[s.model]), s.bit) << "seed " << seed;
      }
    }
    EXPECT_TRUE(dec.FinishedCleanly())
        << "seed " << seed << ": " << bytes.size() << " bytes, read " << dec.bytes_read();
  }
}

TEST(RangeCoderTest, SkewedBitsCostFarLessThanOneBitEach) {
  RangeEncoder enc;
  BitModel m;
  for (int i = 0; i < 10000; ++i) enc.EncodeBit(m, i % 100 == 0);
  // Entropy of p = 0.01 is 0.081 bit; 10000 bits at one bit each would be 1250 bytes.
  EXPECT_LT(enc.Finish().size(), 160u);
}

TEST(RangeCoderTest, EmptyStreamIsEmpty) {
  RangeEncoder enc;
  EXPECT_EQ(enc.Finish().size(), 0u);
}

TEST(RangeCoderTest, TrailingGarbageIsDetected) {
  RangeEncoder enc;
  BitModel m;
  for (int i = 0; i < 100; ++i) enc.EncodeBit(m, i % 3 == 0);
  std::string bytes = enc.Finish();
  bytes += std::string(8, '\x7f');
  RangeDecoder dec(bytes);
  BitModel dm;
  for (int i = 0; i < 100; ++i) dec.DecodeBit(dm);
  EXPECT_FALSE(dec.FinishedCleanly());
}

}  // namespace
}  // namespace mimic
