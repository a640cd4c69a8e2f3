// HOST:PORT text as every program takes it (--peer, --listen, --target):
// "127.0.0.1:5004", "[::1]:5004" (or "::1:5004", split at the last colon),
// "localhost:5004", and, where the caller gives a default host, a bare
// "5004". The one parser, so the programs accept the same spellings.
//
// Thread-safety: reentrant. ResolveHostPort may block on DNS (start-up only).
#pragma once

#include <cstdint>
#include <string>

#include "common/base/status.h"
#include "common/transport/peer_address.h"

namespace mimic {

struct HostPortRules {
  // The host a bare "PORT" means; empty: a host is required.
  std::string default_host;
  // Port 0 (any free port) is accepted: for addresses to listen on.
  bool allow_port_zero = false;
};

struct HostPort {
  std::string host;  // without the brackets of "[v6]"
  uint16_t port = 0;
};

// kInvalidArgument naming what is wrong: no port, a port that is not a
// number in range, an empty host, an unclosed "[".
StatusOr<HostPort> ParseHostPort(const std::string& text, const HostPortRules& rules = {});

// ParseHostPort with a numeric host (IPv4 or IPv6 text): never blocks.
StatusOr<PeerAddress> ParseNumericHostPort(const std::string& text,
                                           const HostPortRules& rules = {});

// ParseHostPort, the host resolved if it is a name (the first address
// getaddrinfo returns). kNotFound if it does not resolve.
StatusOr<PeerAddress> ResolveHostPort(const std::string& text, const HostPortRules& rules = {});

}  // namespace mimic
