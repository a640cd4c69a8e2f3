// BlobTransfer: a one-time payload (the sender's appearance, issue 14) sent
// reliably inside the UDP session beside the animation stream, which never
// waits for it. Socket-free and clock-free: the sessions carry the offer,
// the chunks and the acknowledgements, and call these with their times.
//
//   offer   (in the Hello): size, chunk count and the BLAKE2b-256 hash of
//           the whole payload — the payload's name: a receiver that holds
//           a payload with that hash (BlobCache) asks for nothing.
//   chunks  numbered 0..n-1, kChunkBytes each (the last shorter), sent
//           new ones first, then again those not acknowledged within the
//           retransmission timeout; at most `budget` a call, so the
//           transfer takes a bounded share of the link.
//   acks    the receiver's bitmap of the chunks it holds (in its
//           keepalives), so a lost ack costs nothing but a resend.
//
// The receiver checks every chunk against the offer (index, length) and
// the whole against the hash; a mismatch drops what it holds and counts
// it. Chunks of an interrupted transfer are kept while the offer (hash)
// stays the same, so a sender that restarts resumes it.
//
// Limits: payloads of at most kMaxBlobBytes (kMaxChunks chunks).
// Thread-safety: values; one owner each.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/base/clock.h"
#include "common/base/status.h"

namespace mimic {

using BlobHash = std::array<uint8_t, 32>;  // kBlobHashBytes

inline constexpr size_t kBlobChunkBytes = 1000;
inline constexpr size_t kMaxBlobBytes = 64 * 1024;
inline constexpr size_t kMaxBlobChunks = (kMaxBlobBytes + kBlobChunkBytes - 1) / kBlobChunkBytes;
inline constexpr size_t kMaxBlobBitmapWords = (kMaxBlobChunks + 63) / 64;
inline constexpr size_t kBlobHashBytes = 32;

BlobHash HashBlob(const std::vector<uint8_t>& bytes);
std::string HexOf(const BlobHash& hash);

struct BlobOffer {
  uint32_t size = 0;
  BlobHash hash{};
  uint32_t chunk_count() const {
    return static_cast<uint32_t>((size + kBlobChunkBytes - 1) / kBlobChunkBytes);
  }
};

// Which chunks a receiver holds: bit i of word i / 64.
using ChunkBitmap = std::vector<uint64_t>;

struct BlobChunk {
  uint32_t index = 0;
  std::vector<uint8_t> bytes;
};

class BlobSender {
 public:
  static constexpr Micros kRetransmitUs = 400'000;

  // kInvalidArgument for an empty or oversized payload.
  static StatusOr<BlobSender> Create(std::vector<uint8_t> bytes);

  const BlobOffer& offer() const { return offer_; }
  // Up to `budget` chunks due at `now`: those never sent nor acknowledged
  // (a resumed transfer acknowledges some before sending) first, in order, then
  // those unacknowledged for kRetransmitUs. Nothing once complete().
  std::vector<BlobChunk> Due(Micros now, int budget);
  // The receiver's bitmap: what it holds now (bits beyond the chunk count
  // are ignored). A chunk it no longer holds (it dropped a transfer that
  // failed its hash) is due again; a stale report costs at most resends.
  void OnAck(const ChunkBitmap& held);
  // A new session: nothing is in flight; `held` is what the receiver kept.
  void Restart(const ChunkBitmap& held);
  bool complete() const { return acked_ == offer_.chunk_count(); }
  int64_t chunks_sent() const { return chunks_sent_; }

 private:
  explicit BlobSender(std::vector<uint8_t> bytes);
  std::vector<uint8_t> bytes_;
  BlobOffer offer_;
  std::vector<Micros> sent_at_;  // per chunk; -1: never
  std::vector<bool> acked_bits_;
  uint32_t acked_ = 0;
  int64_t chunks_sent_ = 0;
};

struct BlobReceiverStats {
  int64_t chunks = 0;      // accepted
  int64_t duplicates = 0;  // already held
  int64_t refused = 0;     // out of range or of the wrong length
  int64_t hash_failures = 0;
};

class BlobReceiver {
 public:
  // Starts (or keeps, when the hash is the same) a transfer. kInvalidArgument
  // for an offer over the limits; the receiver then holds nothing.
  Status Offer(const BlobOffer& offer);
  // A chunk of the current offer; false when it was refused or a duplicate.
  bool OnChunk(const BlobChunk& chunk);
  // The whole payload once every chunk is in and the hash matches.
  const std::optional<std::vector<uint8_t>>& payload() const { return payload_; }
  ChunkBitmap Held() const;
  bool active() const { return offer_.has_value(); }
  const BlobReceiverStats& stats() const { return stats_; }

 private:
  std::optional<BlobOffer> offer_;
  std::vector<std::vector<uint8_t>> chunks_;
  std::vector<bool> have_;
  uint32_t held_ = 0;
  std::optional<std::vector<uint8_t>> payload_;
  BlobReceiverStats stats_;
};

// Payloads kept by hash in a directory (one file each, named by the hex
// hash, written atomically), so a receiver that has one asks for nothing.
class BlobCache {
 public:
  explicit BlobCache(std::string dir) : dir_(std::move(dir)) {}
  // The payload with this hash, or nullopt (missing, unreadable, or its
  // bytes no longer hash to its name: such a file is ignored).
  std::optional<std::vector<uint8_t>> Load(const BlobHash& hash) const;
  Status Store(const std::vector<uint8_t>& bytes) const;

 private:
  std::string dir_;
};

}  // namespace mimic
