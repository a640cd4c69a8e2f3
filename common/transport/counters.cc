#include "common/transport/counters.h"

#include <cstdio>

namespace mimic {

const char* RejectReasonName(RejectReason reason) {
  switch (reason) {
    case RejectReason::kMalformed: return "malformed";
    case RejectReason::kOversized: return "oversized";
    case RejectReason::kWrongPeer: return "wrong_peer";
    case RejectReason::kWrongSession: return "wrong_session";
    case RejectReason::kAuthFailed: return "auth_failed";
    case RejectReason::kReplay: return "replay";
    case RejectReason::kIncompatible: return "incompatible";
    case RejectReason::kCount: break;
  }
  return "unknown";
}

uint64_t Counters::rejected_total() const {
  uint64_t total = 0;
  for (uint64_t n : rejected) total += n;
  return total;
}

std::string Counters::Summary() const {
  char buf[256];
  std::snprintf(buf, sizeof(buf),
                "rx %llu lost %llu late %llu dup %llu skipped %llu rejected %llu",
                static_cast<unsigned long long>(frames_received),
                static_cast<unsigned long long>(frames_lost),
                static_cast<unsigned long long>(frames_late),
                static_cast<unsigned long long>(frames_duplicate),
                static_cast<unsigned long long>(frames_undecodable),
                static_cast<unsigned long long>(rejected_total()));
  std::string out = buf;
  if (bundles_out_of_window != 0) out += " far " + std::to_string(bundles_out_of_window);
  if (audio_blocks_received != 0) out += " voice rx " + std::to_string(audio_blocks_received);
  if (audio_frames_played + audio_frames_concealed != 0) {
    out += " voice played " + std::to_string(audio_frames_played) + " concealed " +
           std::to_string(audio_frames_concealed) + " late " + std::to_string(audio_frames_late);
  }
  std::string detail;
  for (int i = 0; i < kNumRejectReasons; ++i) {
    if (rejected[i] == 0) continue;
    if (!detail.empty()) detail += ", ";
    detail += RejectReasonName(static_cast<RejectReason>(i));
    detail += ' ';
    detail += std::to_string(rejected[i]);
  }
  if (!detail.empty()) {
    out += " (";
    out += detail;
    out += ")";
  }
  return out;
}

Counters CombineCounters(const Counters& transport, const Counters& playout) {
  Counters c = transport;
  c.frames_received = playout.frames_received;
  c.frames_lost = playout.frames_lost;
  c.frames_late = playout.frames_late;
  c.frames_duplicate = playout.frames_duplicate;
  c.frames_undecodable = playout.frames_undecodable;
  c.bundles_out_of_window = playout.bundles_out_of_window;
  c.audio_frames_played = playout.audio_frames_played;
  c.audio_frames_concealed = playout.audio_frames_concealed;
  c.audio_frames_late = playout.audio_frames_late;
  return c;
}

}  // namespace mimic
