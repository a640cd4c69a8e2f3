#include "common/transport/session_types.h"

#include <cstdio>

#include "common/transport/datagram.h"

namespace mimic {

void QueueDatagram(const wire::Datagram& message, const SessionKey* key, Direction dir,
                   uint64_t seal_session_id, uint64_t seal_sequence, const PeerAddress& to,
                   Outbox* out, Counters* counters) {
  out->push_back({to, EncodeDatagram(message, key, dir, seal_session_id, seal_sequence)});
  ++counters->datagrams_sent;
}

bool AcceptInSession(const DecodedDatagram& datagram, ReplayWindow* window, Counters* counters) {
  if (datagram.sealed) {
    if (!window->Check(datagram.seal_sequence)) {
      counters->Reject(RejectReason::kReplay);
      return false;
    }
    window->Mark(datagram.seal_sequence);
  }
  ++counters->datagrams_received;
  return true;
}

const char* SessionEventName(SessionEventKind kind) {
  switch (kind) {
    case SessionEventKind::kConnected:
      return "connected";
    case SessionEventKind::kPeerLost:
      return "peer lost";
    case SessionEventKind::kRejectedByPeer:
      return "rejected by peer";
    case SessionEventKind::kHelloRefused:
      return "refused hello";
    case SessionEventKind::kClosedByPeer:
      return "closed by peer";
    case SessionEventKind::kPeerRestarted:
      return "peer restarted";
    case SessionEventKind::kKeyMismatch:
      return "key mismatch";
    case SessionEventKind::kWrongPeer:
      return "refused another sender";
    case SessionEventKind::kAppearance:
      return "appearance";
  }
  return "unknown";
}

std::string EventLine(const SessionEvent& e) {
  const std::string peer = e.peer.ToString();
  std::string out;
  switch (e.kind) {
    case SessionEventKind::kConnected:
      out = "connected to " + peer + (e.detail.empty() ? "" : " (" + e.detail + ")");
      return out;
    case SessionEventKind::kKeyMismatch:
      out = "key mismatch with " + peer;
      break;
    case SessionEventKind::kWrongPeer:
      out = "refused another sender, " + peer;
      break;
    case SessionEventKind::kAppearance:
      return "appearance: " + e.detail;
    default:
      out = std::string(SessionEventName(e.kind)) + " (" + peer + ")";
      break;
  }
  if (!e.detail.empty()) out += ": " + e.detail;
  return out;
}

std::string DescribeEvent(const SessionEvent& e) {
  char sid[32];
  std::snprintf(sid, sizeof(sid), "%016llx", static_cast<unsigned long long>(e.session_id));
  std::string out =
      std::string(SessionEventName(e.kind)) + " " + e.peer.ToString() + " (session " + sid + ")";
  if (!e.detail.empty()) out += ": " + e.detail;
  return out;
}

}  // namespace mimic
