// ReceiverSession: the receiving side's session state machine
// (docs/session.md). No sockets, no clock: the caller passes datagrams and
// the time, sends the Outbox and feeds the delivered bundles to the playout.
//
//   kListening --Hello (version, muscle set id+version, count match)
//        │        without this receiver's cookie → Challenge(cookie), no state
//        ├─ with a valid cookie (this run, this address and nonce, ≤ 2
//        │  cookie epochs old) --> kOpen
//        └─ mismatch → Reject(reason) to the sender, stay kListening
//   The cookie makes a Hello prove it is fresh: one replayed from a capture
//   (after this receiver restarted, or from another address) is answered
//   with a Challenge that only a sender with the key (or, unkeyed, at that
//   address) can answer, so it can never bind a session and lock the real
//   sender out.
//   kOpen: bound to the peer's address+port and a random non-zero session id.
//     datagram from another address          → dropped, kWrongPeer
//     other session id                       → dropped, kWrongSession
//     sealed sequence seen / too old         → dropped, kReplay
//     Hello, same peer, same nonce           → Accept resent (it was lost)
//     Hello, same peer, new nonce            → peer restarted: new session
//     Bye, or nothing valid for 3 s          → kListening
//   Keepalive to the peer every 500 ms (250 ms while the stream carries
//   protection: the path loses, and the sender times out after 3 s),
//   carrying our counters and the
//   channel's loss (ChannelLossMeter); sooner (at most every
//   kEarlyReportUs) when frames turn up undecodable (a refresh request),
//   or when the channel loses packets and the stream carries no
//   protection yet, so the sender protects within a round trip, not
//   half a second.
//   A FramePacket/Keepalive for a session we do not know (we restarted)
//   gets a Bye back (at most one per 500 ms), so the sender re-hellos at once.
//   A Hello we cannot open (another passphrase, or a key on one side only)
//   gets a clear KeyMismatch back (at most 4 a second, never longer than the
//   Hello) and a kKeyMismatch event naming the sender's address; datagrams
//   from another address while open, a kWrongPeer event naming it.
//   Events: one a second at most, one per address every 5 s (wrong peer 10 s).
//   The appearance (docs/wire-format.md, "Appearance transfer"): a Hello's
//   offer is answered in the Accept — not wanted when this receiver takes
//   none or already holds that hash (appearance_lookup), else wanted, with
//   the chunks it kept of an earlier session's transfer of the same
//   payload — and the state goes in every report while it is wanted or a
//   chunk came since (sooner, at most every kEarlyReportUs, when chunks
//   come). Chunks are checked against the offer; a whole that fails its
//   hash is dropped and counted, and asked for again.
//
// Thread-safety: none; drive one instance from one thread (the io thread).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "common/audio/audio_types.h"
#include "common/codec/codec_types.h"
#include "common/transport/blob_transfer.h"
#include "common/transport/channel_loss.h"
#include "common/transport/counters.h"
#include "common/transport/crypto.h"
#include "common/transport/session_types.h"

namespace mimic {

// A sender's appearance, complete: the payload and where it came from.
// Empty bytes: the session's sender offers none (the generic face).
struct ReceivedAppearance {
  std::vector<uint8_t> bytes;
  BlobHash hash{};
  bool from_cache = false;     // appearance_lookup had it: nothing was sent
  Micros session_open_us = 0;  // the session's start (its Hello accepted)
  Micros complete_us = 0;      // when the last chunk came (or the lookup)
};

class ReceiverSession {
 public:
  enum class State { kListening, kOpen };

  explicit ReceiverSession(SessionConfig config);

  // Bundles from valid FramePackets are appended to `bundles`; their audio
  // blocks (voice, when granted) to `audio` when it is set, else dropped.
  void OnDatagram(const PeerAddress& from, std::string_view bytes, Micros now, Outbox* out,
                  std::vector<EncodedBundle>* bundles, std::vector<EncodedAudio>* audio = nullptr);
  // Keepalives and the peer timeout; call at least every 50 ms.
  void OnTimer(Micros now, Outbox* out);
  // Sends Bye (if open) and returns to kListening.
  void Close(const std::string& reason, Outbox* out);

  // The playout's frame counters, reported to the sender in keepalives.
  void SetPlayoutCounters(const Counters& playout);
  static constexpr Micros kEarlyReportUs = 100'000;
  const ChannelLossMeter& channel() const { return channel_; }

  State state() const { return state_; }
  uint64_t session_id() const { return session_id_; }
  const PeerAddress& peer() const { return peer_; }
  const std::string& peer_name() const { return peer_name_; }
  uint32_t peer_frame_rate_millihz() const { return peer_frame_rate_; }
  // The audio mode granted to this session's sender (kNone = no audio).
  AudioMode audio_mode() const { return audio_mode_; }
  // The session's appearance once it is complete (or found in the cache),
  // or, at the session's start, that its sender offers none: handed out
  // once per session.
  std::optional<ReceivedAppearance> TakeAppearance();
  const Counters& counters() const { return counters_; }
  std::vector<SessionEvent> TakeEvents();

 private:
  void HandleHello(const PeerAddress& from, const wire::Hello& hello, size_t datagram_bytes,
                   Micros now, Outbox* out);
  bool CookieValid(const PeerAddress& from, const wire::Hello& hello, Micros now) const;
  void SendAccept(Outbox* out);
  void SendReject(const PeerAddress& to, uint64_t nonce, const std::string& reason, Outbox* out);
  void MaybeByeUnknown(const PeerAddress& to, uint64_t sid, Micros now, Outbox* out);
  void OnUnopenedHello(const PeerAddress& from, uint64_t echo, size_t datagram_bytes, Micros now,
                       Outbox* out);
  void OnWrongPeer(const PeerAddress& from, Micros now);
  void SendSessionMessage(wire::Datagram& d, Outbox* out);
  void SendKeepalive(Micros now, Outbox* out);
  void OfferAppearance(const wire::Hello& hello, Micros now);
  void FillAppearanceState(wire::AppearanceState* s) const;
  void OnAppearanceChunk(const wire::AppearanceChunk& c, size_t datagram_bytes, Micros now);
  // Whether news the sender should hear now has come since the last report.
  bool ReportIsUrgent() const;
  void Emit(SessionEventKind kind, std::string detail);
  bool NonceSeen(uint64_t nonce) const;
  const SessionKey* key() const { return config_.key ? &*config_.key : nullptr; }

  SessionConfig config_;
  CookieSecret cookie_secret_;
  State state_ = State::kListening;
  PeerAddress peer_;
  std::string peer_name_;
  uint32_t peer_frame_rate_ = 0;
  uint64_t session_id_ = 0;
  uint64_t client_nonce_ = 0;
  uint32_t granted_caps_ = 0;
  AudioMode audio_mode_ = AudioMode::kNone;
  Micros last_heard_ = 0;
  Micros next_keepalive_ = 0;
  Micros last_unknown_bye_ = INT64_MIN / 2;
  Micros last_mismatch_reply_ = INT64_MIN / 2;
  Micros last_mismatch_event_ = INT64_MIN / 2;
  PeerAddress last_mismatch_from_;
  Micros last_wrong_peer_event_ = INT64_MIN / 2;
  PeerAddress last_wrong_peer_;
  uint64_t tx_sequence_ = 0;
  uint64_t peer_send_time_ = 0;
  // v5 compact FramePackets: the sender's clock minus ours, from the Hello
  // that opened the session, around which their 16-bit times are read.
  Micros peer_clock_offset_ = 0;
  ReplayWindow rx_window_;
  // Client nonces of sessions opened before: a Hello reusing one is a replay
  // (a real sender draws a new nonce for every hello cycle).
  std::array<uint64_t, 16> seen_nonces_{};
  size_t seen_next_ = 0;
  Counters counters_;
  Counters playout_;
  ChannelLossMeter channel_;
  bool stream_protected_ = false;  // the newest packet carried copies or was a repeat
  uint64_t reported_undecodable_ = 0;
  uint64_t reported_channel_lost_ = 0;
  Micros last_early_report_ = INT64_MIN / 2;
  // The appearance: the transfer (kept across sessions while the offer is
  // the same, so a restarted sender resumes), this session's offer, and
  // the payload waiting for TakeAppearance.
  BlobReceiver appearance_rx_;
  std::optional<BlobOffer> offer_;
  bool appearance_wanted_ = false;
  uint64_t chunks_since_report_ = 0;
  Micros session_open_us_ = 0;
  std::optional<ReceivedAppearance> appearance_ready_;
  std::vector<SessionEvent> events_;
};

}  // namespace mimic
