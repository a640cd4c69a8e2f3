// What the one-time appearance transfer costs (docs/wire-format.md,
// "Appearance transfer"), apart from the stream's kbit/s: the payload, the
// chunk datagrams that carry it once (the session's own encoding, unsealed
// and sealed) and what its offer adds to each Hello. Lost chunks are sent
// again; this is the cost without loss.
//
// Units: bytes; wire figures add 28 bytes of IPv4/UDP headers a datagram.
// Thread-safety: pure functions.
#pragma once

#include <cstdint>
#include <vector>

#include "common/base/status.h"

namespace mimic {

struct AppearanceCost {
  uint64_t payload_bytes = 0;          // the serialised appearance
  uint64_t jpeg_bytes = 0;             // of which its picture
  uint64_t datagrams = 0;              // chunks, one datagram each
  uint64_t datagram_bytes = 0;         // UDP payloads, unsealed
  uint64_t sealed_datagram_bytes = 0;  // with --key
  uint64_t wire_bytes_ipv4 = 0;        // datagram_bytes + 28 a datagram
  uint64_t sealed_wire_bytes_ipv4 = 0;
  uint64_t hello_offer_bytes = 0;  // added to every Hello by the offer
};

// kInvalidArgument for a payload the transfer refuses (empty, too big).
StatusOr<AppearanceCost> MeasureAppearanceCost(const std::vector<uint8_t>& payload,
                                               uint64_t jpeg_bytes);

}  // namespace mimic
