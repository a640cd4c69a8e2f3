#include "common/codec/range_coder.h"

#include <cmath>

namespace mimic {
namespace {
constexpr uint32_t kTop = 1u << 24;
}  // namespace

int BitModel::CostQ8(int bit) const {
  const double p0 = static_cast<double>(p) / kProbOne;
  return static_cast<int>(std::lround(-256.0 * std::log2(bit ? 1.0 - p0 : p0)));
}

void RangeEncoder::EncodeBit(BitModel& model, int bit) {
  const uint32_t bound = (range_ >> kProbBits) * model.p;
  if (bit == 0) {
    range_ = bound;
  } else {
    low_ += bound;
    range_ -= bound;
  }
  model.Update(bit);
  while (range_ < kTop) {
    range_ <<= 8;
    ShiftLow();
  }
}

void RangeEncoder::EncodeBypass(uint32_t value, int bits) {
  for (int i = bits - 1; i >= 0; --i) {
    range_ >>= 1;
    if ((value >> i) & 1u) low_ += range_;
    while (range_ < kTop) {
      range_ <<= 8;
      ShiftLow();
    }
  }
}

// Emits the top byte of low_ once it can no longer change: a byte of 0xFF
// may still receive a carry, so runs of them wait in cache_size_.
void RangeEncoder::ShiftLow() {
  if (static_cast<uint32_t>(low_) < 0xFF000000u || (low_ >> 32) != 0) {
    const uint8_t carry = static_cast<uint8_t>(low_ >> 32);
    uint8_t temp = cache_;
    do {
      if (first_byte_) {
        first_byte_ = false;  // always zero: the coder never carries into it
      } else {
        out_.push_back(static_cast<char>(static_cast<uint8_t>(temp + carry)));
      }
      temp = 0xFF;
    } while (--cache_size_ != 0);
    cache_ = static_cast<uint8_t>(low_ >> 24);
  }
  ++cache_size_;
  low_ = (low_ & 0x00FFFFFFu) << 8;
}

std::string RangeEncoder::Finish() {
  // Any value in [low, low + range) decodes the same symbols. Choose the one
  // with the most trailing zero bytes: the decoder supplies those itself.
  for (int zero_bytes = 4; zero_bytes >= 0; --zero_bytes) {
    const uint64_t mask = zero_bytes == 4 ? 0xFFFFFFFFull : (1ull << (8 * zero_bytes)) - 1;
    const uint64_t v = (low_ + mask) & ~mask;
    if (v >= low_ && v < low_ + range_) {
      low_ = v;
      break;
    }
  }
  for (int i = 0; i < 5; ++i) ShiftLow();
  for (int i = 0; i < kMaxImplicitBytes && !out_.empty() && out_.back() == '\0'; ++i) {
    out_.pop_back();
  }
  std::string result;
  result.swap(out_);
  *this = RangeEncoder();
  return result;
}

RangeDecoder::RangeDecoder(std::string_view bytes) : in_(bytes) {
  for (int i = 0; i < 4; ++i) code_ = (code_ << 8) | NextByte();
}

uint8_t RangeDecoder::NextByte() {
  const uint8_t b = pos_ < in_.size() ? static_cast<uint8_t>(in_[pos_]) : 0;
  ++pos_;
  return b;
}

int RangeDecoder::DecodeBit(BitModel& model) {
  const uint32_t bound = (range_ >> kProbBits) * model.p;
  int bit;
  if (code_ < bound) {
    range_ = bound;
    bit = 0;
  } else {
    code_ -= bound;
    range_ -= bound;
    bit = 1;
  }
  model.Update(bit);
  while (range_ < kTop) {
    range_ <<= 8;
    code_ = (code_ << 8) | NextByte();
  }
  return bit;
}

uint32_t RangeDecoder::DecodeBypass(int bits) {
  uint32_t value = 0;
  for (int i = 0; i < bits; ++i) {
    range_ >>= 1;
    uint32_t bit = 0;
    if (code_ >= range_) {
      code_ -= range_;
      bit = 1;
    }
    value = (value << 1) | bit;
    while (range_ < kTop) {
      range_ <<= 8;
      code_ = (code_ << 8) | NextByte();
    }
  }
  return value;
}

bool RangeDecoder::FinishedCleanly() const {
  return pos_ >= in_.size() && pos_ - in_.size() <= static_cast<size_t>(kMaxImplicitBytes);
}

}  // namespace mimic
