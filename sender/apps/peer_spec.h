// The sender's --peer HOST:PORT ("127.0.0.1:5004", "[::1]:5004",
// "localhost:5004"): common/transport/host_port.h's parser, a name resolved
// once, at start-up, and errors that say it is the peer.
//
// Thread-safety: reentrant.
#pragma once

#include <string>

#include "common/base/status.h"
#include "common/transport/peer_address.h"

namespace mimic {

// kInvalidArgument for a malformed spec; kNotFound if the name does not resolve.
StatusOr<PeerAddress> ResolvePeer(const std::string& spec);

}  // namespace mimic
