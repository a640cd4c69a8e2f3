// Adaptive binary range coder: the entropy coder under the motor codec.
//
// A carry-propagating binary arithmetic coder over a 32-bit range with
// 12-bit adaptive probabilities (after the LZMA family of coders; the code
// here is Mimic's own). Each coded bit names a BitModel, the adaptive
// estimate of P(bit = 0) in units of 1/4096:
//     bound = (range >> 12) * p;   bit 0 -> range = bound
//                                  bit 1 -> low += bound, range -= bound
//     after coding, p moves 1/2^s of the way toward the coded bit, where
//     s = min(1 + bits coded so far with this model, kAdaptShift): a fresh
//     model learns fast (a running average), a trained one tracks slowly.
//     p stays in [kProbMin, kProbOne - kProbMin] so no bit costs more than
//     log2(4096 / kProbMin) = 7 bits.
// When range falls below 2^24 one byte is shifted out (encoder) or in
// (decoder). Bypass bits split the range in half without a model.
//
// Framing (docs/bitstream.md): the encoder drops the always-zero leading
// byte a carry-propagating coder produces, picks a final value with as
// many trailing zero bytes as the final interval allows, and strips up to
// kMaxImplicitBytes trailing zero bytes. The decoder reads zeros past the
// end of its input, counts how many it read, and the caller checks
// FinishedCleanly(): every input byte consumed, and no more than
// kMaxImplicitBytes read past the end.
//
// Thread-safety: values; one owner each.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace mimic {

inline constexpr int kProbBits = 12;
inline constexpr uint32_t kProbOne = 1u << kProbBits;
inline constexpr int kAdaptShift = 4;
inline constexpr uint16_t kProbMin = 32;
inline constexpr int kMaxImplicitBytes = 4;

// Adaptive estimate of P(bit = 0), in (0, 4096).
struct BitModel {
  uint16_t p = kProbOne / 2;
  uint8_t count = 0;  // bits coded so far, saturating at kAdaptShift
  void Update(int bit) {
    const int shift = count < kAdaptShift ? count + 1 : kAdaptShift;
    if (count < kAdaptShift) ++count;
    int next = bit ? p - (p >> shift) : p + ((kProbOne - p) >> shift);
    next = next < kProbMin                   ? kProbMin
           : next > int{kProbOne - kProbMin} ? kProbOne - kProbMin
                                             : next;
    p = static_cast<uint16_t>(next);
  }
  // Cost in 1/256 bit of coding `bit` with this model (for analysis only).
  int CostQ8(int bit) const;
};

class RangeEncoder {
 public:
  void EncodeBit(BitModel& model, int bit);
  void EncodeBypass(uint32_t value, int bits);  // msb first, bits <= 24
  // Ends the stream and returns the bytes. The encoder is reset.
  std::string Finish();
  // Bytes the stream would take if finished now (upper bound, for rate control).
  size_t PendingBytes() const { return out_.size() + cache_size_ + 4; }

 private:
  void ShiftLow();
  uint64_t low_ = 0;
  uint32_t range_ = 0xFFFFFFFFu;
  uint8_t cache_ = 0;
  uint64_t cache_size_ = 1;
  bool first_byte_ = true;  // the leading zero byte is never written
  std::string out_;
};

class RangeDecoder {
 public:
  explicit RangeDecoder(std::string_view bytes);
  int DecodeBit(BitModel& model);
  uint32_t DecodeBypass(int bits);
  // True if the input was consumed exactly (see header comment).
  bool FinishedCleanly() const;
  size_t bytes_read() const { return pos_; }

 private:
  uint8_t NextByte();
  std::string_view in_;
  size_t pos_ = 0;  // may exceed in_.size(): implicit zero bytes read
  uint32_t range_ = 0xFFFFFFFFu;
  uint32_t code_ = 0;
};

}  // namespace mimic
