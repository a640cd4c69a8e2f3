// Parsing of HOST:PORT peer specs shared by the apps: "127.0.0.1:5004",
// "[::1]:5004", "localhost:5004". Names are resolved once, at start-up.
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
