// SenderSession: the sending side's session state machine (docs/session.md),
// with no sockets and no clock of its own: the caller passes each received
// datagram, the current time, and sends what lands in the Outbox.
//
//   kIdle --Start--> kHelloSent --valid Accept--> kOpen
//   kHelloSent: Hello resent after 200 ms, doubling to 2 s, each ×U(0.75,1.25);
//          a Challenge to our nonce → the Hello again at once, with its
//          cookie (and every retry after carries it)
//   kOpen: Keepalive after 1 s without sending anything (and every 5 s for
//          the RTT echo); nothing valid from the receiver for 3 s,
//          or a Bye for our session → kHelloSent with a fresh client nonce
//   Reject → stays in kHelloSent, keeps retrying (the receiver may be
//          reconfigured or restarted; no user action is needed)
//   KeyMismatch echoing one of our last 8 Hellos → counted
//          (key_mismatches), a kKeyMismatch event once per hello cycle,
//          and still retrying: giving up is the app's decision
//
// Loss protection, adaptive (docs/wire-format.md, "Loss protection"): each
// receiver Keepalive reports the channel's loss before any repair
// (ChannelLossMeter; from an older receiver, its playout counters); the
// session keeps a loss estimate (up at once, halfway down each report)
// and protects in proportion, and not at all without loss
// (ProtectionFor):
//   redundancy  each FramePacket also carries the 1-3 bundles sent before
//               it (FramePacket.redundant), so a frame is gone only if
//               every packet carrying it is;
//   repeats     at heavy loss, the packet again 1-2 times, evenly between
//               it and the next (FramePacket.repeat): how long the face
//               waits is how long no datagram gets through, and at 30 %
//               loss one a frame leaves runs of four or five lost a
//               minute (200 ms at 24 fps), copies or not;
//   intra       while protecting, an intra frame at least every
//               kProtectedIntraFrames frames, and on any report of
//               undecodable frames, at once (a refresh request): both by
//               bumping session_generation(), on which the encoder starts
//               its next bundle with an intra frame.
// Protection rises at once and falls only after kProtectionHoldUs in which
// the loss never asked for the level held.
//
// The appearance (issue 14; docs/wire-format.md, "Appearance transfer"):
// a payload set before Start is offered in every Hello (size and hash);
// the receiver's Accept says whether it wants it and which chunks it
// holds, and from then on the session sends the missing chunks, one every
// kAppearanceChunkIntervalUs, beside the stream (which never waits for
// them), resending those the receiver's reports do not show within the
// retransmission timeout, until a report says it wants no more. A new
// session (the receiver restarted, the peer was lost) offers it again and
// resumes from the chunks the receiver says it kept.
//
// Only datagrams from the configured receiver address count; the rest are
// dropped and counted (Counters::rejected by RejectReason).
//
// Thread-safety: none; drive one instance from one thread (the io thread).
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "common/codec/codec_types.h"
#include "common/transport/av_mux.h"
#include "common/transport/blob_transfer.h"
#include "common/transport/counters.h"
#include "common/transport/crypto.h"
#include "common/transport/session_types.h"

namespace mimic {

class SenderSession {
 public:
  enum class State { kIdle, kHelloSent, kOpen };

  SenderSession(SessionConfig config, PeerAddress receiver);

  void Start(Micros now, Outbox* out);
  // The appearance to offer from the next Hello on (before Start, or it
  // waits for the next session). kInvalidArgument if empty or over
  // kMaxBlobBytes; the session then offers none.
  Status SetAppearance(std::vector<uint8_t> bytes);
  enum class AppearanceState {
    kNone,       // nothing to offer
    kOffered,    // in the Hello; no answer yet
    kSending,    // the receiver wants it: chunks going out
    kDelivered,  // the receiver has it (sent, or it had it already)
    kDeclined,   // the receiver takes none (--no-appearance, or it predates them)
  };
  AppearanceState appearance_state() const { return appearance_state_; }
  static constexpr Micros kAppearanceChunkIntervalUs = 20'000;
  void OnDatagram(const PeerAddress& from, std::string_view bytes, Micros now, Outbox* out);
  // Retries, keepalives and the peer timeout; call at least every 50 ms
  // (or at next_deadline()).
  void OnTimer(Micros now, Outbox* out);
  Micros next_deadline() const;

  // Queues one FramePacket for the bundle if the session is open. Returns
  // false (bundle dropped) when not open, when the bundle exceeds the
  // maxima, or when it is a P bundle and no intra bundle went out in this
  // session yet: the receiver starts each session afresh and could not
  // decode it (it would count its frames undecodable until the next intra).
  // With audio granted, the bundle may wait (at most audio_packet_us) for
  // audio to share its datagram (av_mux.h).
  bool SendBundle(const EncodedBundle& bundle, Micros now, Outbox* out);
  // Voice: queues coded speech frames if the session is open and the
  // receiver granted our audio mode; false (dropped) otherwise, or when
  // the block exceeds the maxima. Sent with the face (av_mux.h).
  bool SendAudio(const EncodedAudio& audio, Micros now, Outbox* out);
  // The audio mode the receiver granted this session (kNone: no audio).
  AudioMode audio_mode() const { return audio_mode_; }
  // Sends Bye (if open) and returns to kIdle.
  void Close(const std::string& reason, Micros now, Outbox* out);

  State state() const { return state_; }
  uint64_t session_id() const { return session_id_; }
  // Incremented each time a session opens, and when the loss protection
  // asks for an intra frame: the encoder should start the next bundle with
  // an intra frame when this changes.
  uint64_t session_generation() const { return generation_; }
  // Loss protection: earlier bundles repeated in each packet (0 = none),
  // and the loss fraction the receiver reported (smoothed).
  int redundancy() const { return protection_.redundancy; }
  // Repeats of each face packet sent between it and the next (0 = none).
  int repeats() const { return protection_.repeats; }
  double reported_loss() const { return loss_; }
  struct Protection {
    int redundancy = 0;  // earlier bundles in each packet, 0-3
    int repeats = 0;     // copies of each packet spread before the next, 0-2
  };
  // The protection for a loss fraction of the channel (before repair).
  static Protection ProtectionFor(double loss);
  // When the next repeat is due (INT64_MAX: none pending); the link wakes
  // for it, as its 20 ms tick is too coarse for repeats 14 ms apart.
  Micros next_repeat_us() const {
    return state_ == State::kOpen && repeats_left_ > 0 ? next_repeat_ : INT64_MAX;
  }
  static constexpr int kProtectedIntraFrames = 4;
  static constexpr Micros kProtectionHoldUs = 10'000'000;
  const PeerAddress& receiver() const { return receiver_; }
  const Counters& counters() const { return counters_; }
  // The receiver's last Keepalive (its counters), if any this session.
  const wire::Keepalive& peer_report() const { return peer_report_; }
  // Round-trip time from the keepalive echo, or -1 before the first.
  Micros rtt_us() const { return rtt_us_; }
  std::vector<SessionEvent> TakeEvents();
  // What the last believed KeyMismatch said ("" = none yet).
  const std::string& key_mismatch() const { return key_mismatch_; }

 private:
  void SendHello(Micros now, Outbox* out);
  void Rehello(Micros now, Outbox* out);  // new nonce, back-off reset
  void Emit(SessionEventKind kind, std::string detail);
  void SendSessionMessage(wire::Datagram& d, Outbox* out);
  void OnReport(const wire::Keepalive& report, Micros now);
  void SendMuxed(std::vector<MuxedPacket>& packets, Micros now, Outbox* out);
  void SendPacket(const EncodedBundle* face, const EncodedAudio* audio, Micros now, Outbox* out);
  void OnAppearanceState(const wire::AppearanceState& s, bool first);
  void SendAppearanceChunks(Micros now, Outbox* out);
  const SessionKey* key() const { return config_.key ? &*config_.key : nullptr; }

  SessionConfig config_;
  PeerAddress receiver_;
  std::mt19937_64 rng_;
  State state_ = State::kIdle;
  uint64_t client_nonce_ = 0;
  std::string cookie_;  // the receiver's Challenge cookie for client_nonce_
  uint64_t session_id_ = 0;
  uint64_t generation_ = 0;
  int hello_attempt_ = 0;
  // Our recent Hellos' envelope sequences (keyed) or the nonce (unkeyed):
  // what a genuine KeyMismatch echoes.
  std::array<uint64_t, 8> hello_echoes_{};
  size_t hello_echo_next_ = 0;
  bool mismatch_reported_ = false;  // this hello cycle
  std::string key_mismatch_;
  Micros next_hello_ = 0;
  Micros next_keepalive_ = 0;  // the RTT keepalive
  Micros last_sent_ = 0;
  Micros last_heard_ = 0;
  uint64_t tx_sequence_ = 0;  // sealed envelope sequence, this session
  bool intra_sent_ = false;   // an intra bundle went out this session
  uint64_t peer_send_time_ = 0;
  Micros rtt_us_ = -1;
  ReplayWindow rx_window_;
  wire::Keepalive peer_report_;
  bool have_report_ = false;
  double loss_ = 0;
  Protection protection_;
  Micros last_loss_us_ = 0;
  Micros last_needed_us_ = 0;  // the last report whose loss asked for protection_
  // The channel counters of the previous report (this session).
  uint64_t channel_frames_ = 0;
  uint64_t channel_lost_ = 0;
  bool peer_reads_repeats_ = false;  // it reported channel counters
  // The last face packet, marked a repeat, and when its copies go.
  wire::Datagram repeat_;
  int repeats_left_ = 0;
  Micros next_repeat_ = 0;
  Micros repeat_step_ = 0;
  int64_t frames_since_intra_ = 0;
  std::deque<EncodedBundle> recent_;  // the last bundles sent, for redundancy
  AudioMode audio_mode_ = AudioMode::kNone;
  std::optional<BlobSender> appearance_;
  AppearanceState appearance_state_ = AppearanceState::kNone;
  Micros next_chunk_ = 0;
  AvMuxer mux_;
  std::vector<MuxedPacket> muxed_;  // scratch
  Counters counters_;
  std::vector<SessionEvent> events_;
};

}  // namespace mimic
