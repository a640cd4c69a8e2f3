// Counters a receiving session and its playout keep, for status lines, the
// bitrate tool and tests. Every datagram that is not used is counted under
// exactly one RejectReason.
//
// Units: counts since the counters were created (they survive sessions).
// Thread-safety: plain value; whoever owns one guards it.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace mimic {

enum class RejectReason : uint8_t {
  kMalformed = 0,  // does not parse, a field out of range, wrong message kind
  kOversized,      // longer than kMaxDatagramBytes (or a field over its maximum)
  kWrongPeer,      // from an address other than the session's peer
  kWrongSession,   // carries a session id that is not the current one
  kAuthFailed,     // AEAD tag fails, or plaintext when a key is required
  kReplay,         // sealed sequence already seen or older than the window
  kIncompatible,   // a Hello whose version / muscle set / count we refuse
  kCount
};

inline constexpr int kNumRejectReasons = static_cast<int>(RejectReason::kCount);

const char* RejectReasonName(RejectReason reason);

struct Counters {
  // Transport: datagrams that passed every check.
  uint64_t datagrams_received = 0;
  uint64_t datagrams_sent = 0;
  uint64_t bundles_received = 0;  // FramePackets delivered to the playout
  // Bytes of the datagrams that passed every check (UDP payloads, no IP/UDP
  // headers) and of the codec payloads in their FramePackets: what a live
  // bitrate is computed from (mimic-bitrate --counters).
  uint64_t bytes_received = 0;
  uint64_t payload_bytes_received = 0;
  // Voice, counted apart from the face: AudioFrames blocks and their codec
  // payload bytes (received on the receiver, sent on the sender), and
  // blocks dropped because no audio mode was granted or they did not
  // unpack in it. The face's payload bytes above never include them.
  uint64_t audio_blocks_received = 0;
  uint64_t audio_payload_bytes_received = 0;
  uint64_t audio_blocks_sent = 0;
  uint64_t audio_payload_bytes_sent = 0;
  uint64_t audio_blocks_refused = 0;
  // Audio playout, in codec frames: played as sent, concealed (lost or
  // corrupt), arrived after their time.
  uint64_t audio_frames_played = 0;
  uint64_t audio_frames_concealed = 0;
  uint64_t audio_frames_late = 0;
  // The one-time appearance transfer (blob_transfer.h), counted apart from
  // the stream: its chunks and their datagrams' bytes (sent on the sender,
  // accepted on the receiver; never in bytes_received above), and chunks
  // refused (out of range, wrong length, or the whole failing its hash).
  uint64_t appearance_chunks_sent = 0;
  uint64_t appearance_bytes_sent = 0;
  uint64_t appearance_chunks_received = 0;
  uint64_t appearance_bytes_received = 0;
  uint64_t appearance_chunks_refused = 0;
  // Playout, in frames.
  uint64_t frames_received = 0;     // distinct frames that arrived in time
  uint64_t frames_lost = 0;         // never arrived before their playout time
  uint64_t frames_late = 0;         // arrived after their playout time (dropped)
  uint64_t frames_duplicate = 0;    // arrived twice (second copy dropped)
  uint64_t frames_undecodable = 0;  // skipped waiting for an intra frame
  // Bundles whose frame numbers lay far outside the playout window and did
  // not decode on their own (JitterBuffer): dropped, the stream kept.
  uint64_t bundles_out_of_window = 0;
  // Sessions.
  uint64_t sessions_opened = 0;
  uint64_t hellos_challenged = 0;  // receiver: Hellos answered with a Challenge
  // Hellos the receiver could not open (counted as auth_failed too), and on
  // the sender the KeyMismatch replies to its own Hellos: the passphrases
  // differ (docs/security.md, "Telling a wrong key").
  uint64_t key_mismatches = 0;
  uint64_t peer_timeouts = 0;
  std::array<uint64_t, kNumRejectReasons> rejected{};

  uint64_t rejected_total() const;
  uint64_t rejected_for(RejectReason r) const { return rejected[static_cast<int>(r)]; }
  void Reject(RejectReason r) { ++rejected[static_cast<int>(r)]; }
  // "rx 120 lost 3 late 1 dup 2 skipped 0 rejected 5 (malformed 2, wrong_peer 3)".
  std::string Summary() const;
};

// The transport's counters (datagrams, sessions, rejected) with the
// playout's frame counters, for one status line.
Counters CombineCounters(const Counters& transport, const Counters& playout);

}  // namespace mimic
