#include "sender/apps/peer_spec.h"

#include "common/transport/host_port.h"

namespace mimic {

StatusOr<PeerAddress> ResolvePeer(const std::string& spec) {
  auto peer = ResolveHostPort(spec);
  if (!peer.ok()) return peer.status().WithContext("peer");
  return peer;
}

}  // namespace mimic
