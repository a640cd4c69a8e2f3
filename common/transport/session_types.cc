#include "common/transport/session_types.h"

#include <cstdio>

namespace mimic {

const char* SessionEventName(SessionEventKind kind) {
  switch (kind) {
    case SessionEventKind::kConnected: return "connected";
    case SessionEventKind::kPeerLost: return "peer lost";
    case SessionEventKind::kRejectedByPeer: return "rejected by peer";
    case SessionEventKind::kHelloRefused: return "refused hello";
    case SessionEventKind::kClosedByPeer: return "closed by peer";
    case SessionEventKind::kPeerRestarted: return "peer restarted";
  }
  return "unknown";
}

std::string DescribeEvent(const SessionEvent& e) {
  char sid[32];
  std::snprintf(sid, sizeof(sid), "%016llx", static_cast<unsigned long long>(e.session_id));
  std::string out = std::string(SessionEventName(e.kind)) + " " + e.peer.ToString() +
                    " (session " + sid + ")";
  if (!e.detail.empty()) out += ": " + e.detail;
  return out;
}

}  // namespace mimic
