#include "common/transport/blob_transfer.h"

#include <sodium.h>

#include <algorithm>
#include <cstring>

#include "common/base/file.h"

namespace mimic {

BlobHash HashBlob(const std::vector<uint8_t>& bytes) {
  static const bool ready = sodium_init() >= 0;  // idempotent; picks the implementation
  (void)ready;
  BlobHash h{};
  crypto_generichash(h.data(), h.size(), bytes.data(), bytes.size(), nullptr, 0);
  return h;
}

std::string HexOf(const BlobHash& hash) {
  std::string hex(hash.size() * 2 + 1, '\0');
  sodium_bin2hex(hex.data(), hex.size(), hash.data(), hash.size());
  hex.pop_back();
  return hex;
}

StatusOr<BlobSender> BlobSender::Create(std::vector<uint8_t> bytes) {
  if (bytes.empty()) return InvalidArgument("blob transfer: nothing to send");
  if (bytes.size() > kMaxBlobBytes) {
    return InvalidArgument("blob transfer: " + std::to_string(bytes.size()) +
                           " bytes is over the limit of " + std::to_string(kMaxBlobBytes));
  }
  return BlobSender(std::move(bytes));
}

BlobSender::BlobSender(std::vector<uint8_t> bytes) : bytes_(std::move(bytes)) {
  offer_.size = static_cast<uint32_t>(bytes_.size());
  offer_.hash = HashBlob(bytes_);
  sent_at_.assign(offer_.chunk_count(), -1);
  acked_bits_.assign(offer_.chunk_count(), false);
}

std::vector<BlobChunk> BlobSender::Due(Micros now, int budget) {
  std::vector<BlobChunk> out;
  const uint32_t n = offer_.chunk_count();
  auto take = [&](uint32_t i) {
    const size_t begin = static_cast<size_t>(i) * kBlobChunkBytes;
    const size_t end = std::min(bytes_.size(), begin + kBlobChunkBytes);
    out.push_back({i, std::vector<uint8_t>(bytes_.begin() + static_cast<std::ptrdiff_t>(begin),
                                           bytes_.begin() + static_cast<std::ptrdiff_t>(end))});
    sent_at_[i] = now;
    ++chunks_sent_;
  };
  for (uint32_t i = 0; i < n && static_cast<int>(out.size()) < budget; ++i) {
    if (sent_at_[i] < 0 && !acked_bits_[i]) take(i);
  }
  for (uint32_t i = 0; i < n && static_cast<int>(out.size()) < budget; ++i) {
    if (!acked_bits_[i] && sent_at_[i] >= 0 && now - sent_at_[i] >= kRetransmitUs) take(i);
  }
  return out;
}

void BlobSender::OnAck(const ChunkBitmap& held) {
  const uint32_t n = offer_.chunk_count();
  acked_ = 0;
  for (uint32_t i = 0; i < n; ++i) {
    const size_t word = i / 64;
    acked_bits_[i] = word < held.size() && ((held[word] >> (i % 64)) & 1u);
    acked_ += acked_bits_[i] ? 1 : 0;
  }
}

void BlobSender::Restart(const ChunkBitmap& held) {
  std::fill(sent_at_.begin(), sent_at_.end(), Micros{-1});
  OnAck(held);
}

Status BlobReceiver::Offer(const BlobOffer& offer) {
  if (offer_ && offer_->hash == offer.hash && offer_->size == offer.size) return Status::Ok();
  offer_.reset();
  payload_.reset();
  chunks_.clear();
  have_.clear();
  held_ = 0;
  if (offer.size == 0 || offer.size > kMaxBlobBytes) {
    return InvalidArgument("blob transfer: an offer of " + std::to_string(offer.size) +
                           " bytes (limit " + std::to_string(kMaxBlobBytes) + ")");
  }
  offer_ = offer;
  chunks_.resize(offer.chunk_count());
  have_.assign(offer.chunk_count(), false);
  return Status::Ok();
}

bool BlobReceiver::OnChunk(const BlobChunk& chunk) {
  if (!offer_) {
    ++stats_.refused;
    return false;
  }
  const uint32_t n = offer_->chunk_count();
  const size_t want = chunk.index + 1 < n
                          ? kBlobChunkBytes
                          : offer_->size - static_cast<size_t>(n - 1) * kBlobChunkBytes;
  if (chunk.index >= n || chunk.bytes.size() != want) {
    ++stats_.refused;
    return false;
  }
  if (have_[chunk.index]) {
    ++stats_.duplicates;
    return false;
  }
  chunks_[chunk.index] = chunk.bytes;
  have_[chunk.index] = true;
  ++held_;
  ++stats_.chunks;
  if (held_ < n) return true;
  std::vector<uint8_t> whole;
  whole.reserve(offer_->size);
  for (const auto& c : chunks_) whole.insert(whole.end(), c.begin(), c.end());
  if (HashBlob(whole) != offer_->hash) {
    // Some chunk was not the sender's: start over, counted.
    ++stats_.hash_failures;
    const BlobOffer offer = *offer_;
    offer_.reset();
    (void)Offer(offer);
    return false;
  }
  payload_ = std::move(whole);
  chunks_.clear();
  return true;
}

ChunkBitmap BlobReceiver::Held() const {
  ChunkBitmap bits((have_.size() + 63) / 64, 0);
  for (size_t i = 0; i < have_.size(); ++i) {
    if (have_[i]) bits[i / 64] |= uint64_t{1} << (i % 64);
  }
  return bits;
}

std::optional<std::vector<uint8_t>> BlobCache::Load(const BlobHash& hash) const {
  StatusOr<std::string> bytes = ReadFile(dir_ + "/" + HexOf(hash), kMaxBlobBytes);
  if (!bytes.ok()) return std::nullopt;
  std::vector<uint8_t> out(bytes->begin(), bytes->end());
  if (out.empty() || HashBlob(out) != hash) return std::nullopt;
  return out;
}

Status BlobCache::Store(const std::vector<uint8_t>& bytes) const {
  MIMIC_RETURN_IF_ERROR(MakeDirs(dir_));
  return WriteFileAtomic(
      dir_ + "/" + HexOf(HashBlob(bytes)),
      std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace mimic
