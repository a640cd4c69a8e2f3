#include "sender/bitrate/appearance_cost.h"

#include "common/transport/blob_transfer.h"
#include "common/transport/crypto.h"
#include "common/transport/datagram.h"

namespace mimic {

StatusOr<AppearanceCost> MeasureAppearanceCost(const std::vector<uint8_t>& payload,
                                               uint64_t jpeg_bytes) {
  MIMIC_ASSIGN_OR_RETURN(BlobSender sender, BlobSender::Create(payload));
  MIMIC_ASSIGN_OR_RETURN(const SessionKey key, DeriveSessionKey("a passphrase to measure with"));
  AppearanceCost c;
  c.payload_bytes = payload.size();
  c.jpeg_bytes = jpeg_bytes;
  // A typical session id and envelope sequence (the varint sizes vary by a
  // byte at most).
  const uint64_t session_id = 0x8f3a5c7e91d2b406ull;
  uint64_t sequence = 1000;
  for (const BlobChunk& chunk : sender.Due(0, static_cast<int>(kMaxBlobChunks))) {
    wire::Datagram d;
    auto* m = d.mutable_appearance_chunk();
    m->set_session_id(session_id);
    m->set_index(chunk.index);
    m->set_data(chunk.bytes.data(), chunk.bytes.size());
    ++c.datagrams;
    c.datagram_bytes += EncodeDatagram(d, nullptr, Direction::kSenderToReceiver, 0, 0).size();
    c.sealed_datagram_bytes +=
        EncodeDatagram(d, &key, Direction::kSenderToReceiver, session_id, ++sequence).size();
  }
  c.wire_bytes_ipv4 = c.datagram_bytes + 28 * c.datagrams;
  c.sealed_wire_bytes_ipv4 = c.sealed_datagram_bytes + 28 * c.datagrams;
  wire::Hello h;
  h.mutable_appearance()->set_size(static_cast<uint32_t>(payload.size()));
  h.mutable_appearance()->set_hash(sender.offer().hash.data(), kBlobHashBytes);
  c.hello_offer_bytes = h.ByteSizeLong();
  return c;
}

}  // namespace mimic
