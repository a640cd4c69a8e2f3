// PeerAddress: an IPv4 or IPv6 address and UDP port as a plain value, so the
// session logic can bind to a peer and compare addresses without including
// Asio (the UDP endpoint converts). IPv4 is stored as-is (not v4-mapped).
//
// Thread-safety: value.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "common/base/status.h"

namespace mimic {

struct PeerAddress {
  bool is_v6 = false;
  std::array<uint8_t, 16> bytes{};  // IPv4 uses the first 4
  uint16_t port = 0;

  // "127.0.0.1:5004" or "[::1]:5004".
  std::string ToString() const;

  friend bool operator==(const PeerAddress&, const PeerAddress&) = default;
};

// Parses a numeric "host" (IPv4 dotted quad or IPv6 text) and a port.
StatusOr<PeerAddress> ParsePeerAddress(const std::string& host, uint16_t port);

}  // namespace mimic
