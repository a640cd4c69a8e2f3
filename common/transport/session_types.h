// Values shared by the sender and receiver session state machines
// (sender_session.h, receiver_session.h): configuration, timers, outgoing
// datagrams and the events an app turns into status lines.
//
// Times are microseconds (Micros) on the caller's monotonic clock.
// Thread-safety: values.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/audio/audio_mode.h"
#include "common/base/clock.h"
#include "common/motor/motor_set.h"
#include "common/transport/counters.h"
#include "common/transport/crypto.h"
#include "common/transport/peer_address.h"
#include "proto/mimic/wire.pb.h"

namespace mimic {

struct SessionConfig {
  // What this side speaks; a Hello must match the receiver's exactly.
  uint32_t protocol_version = wire::PROTOCOL_VERSION_7;
  uint32_t muscle_set_id = MotorSetId();
  uint32_t muscle_set_version = kMotorSetVersion;
  uint32_t control_count = kNumControls;
  uint32_t frame_rate_millihz = 30000;
  uint32_t capabilities = wire::CAPABILITY_BUNDLING | wire::CAPABILITY_RANGE_CODER;
  std::string peer_name;          // at most kMaxPeerNameBytes, shown to the far side
  std::optional<SessionKey> key;  // set = every datagram sealed (CAPABILITY_AEAD)
  // Voice (Hello.audio_mode). Sender: the speech mode it offers (kNone =
  // it sends no audio). Receiver: whether it grants a sender's mode; false
  // (--no-audio) answers every Hello with audio_mode 0, so no audio bytes
  // are sent at all.
  AudioMode audio_mode = AudioMode::kNone;
  bool accept_audio = true;
  // Sender: audio waits until this much is pending before it goes out, and
  // a face bundle waits at most this long for audio to ride with it
  // (av_mux.h). 80 ms: 12.5 packets a second.
  Micros audio_packet_us = 80'000;
  // The appearance (receiver): whether it takes a sender's offer at all
  // (false, --no-appearance: every offer is declined, no chunk is sent),
  // and where it looks for one it already holds (a cache keyed by the
  // BLAKE2b-256 hash; unset: it holds none). Called on the io thread.
  bool accept_appearance = true;
  std::function<std::optional<std::vector<uint8_t>>(const std::array<uint8_t, 32>& hash)>
      appearance_lookup;

  // Timers (docs/session.md).
  // Receiver → sender keepalives: often enough that losing every packet for
  // a 3 s timeout is improbable even at 30 % loss (0.3^6).
  Micros keepalive_interval_us = 500'000;
  // Sender → receiver keepalives: only when no other packet went out for
  // this long (FramePackets prove liveness and cost the budget nothing
  // extra), and at least this often for the RTT echo.
  Micros sender_idle_keepalive_us = 1'000'000;
  Micros sender_rtt_keepalive_us = 5'000'000;
  Micros peer_timeout_us = 3'000'000;  // no valid datagram for this long = peer lost
  Micros hello_initial_us = 200'000;   // first Hello retry
  Micros hello_max_us = 2'000'000;     // retry back-off cap
  double hello_jitter = 0.25;          // each retry delay × U(1-j, 1+j)
  uint64_t seed = 0;                   // back-off jitter RNG; 0 = random
};

// A datagram a session wants sent; the caller owns the socket.
struct Outgoing {
  PeerAddress to;
  std::string bytes;
};
using Outbox = std::vector<Outgoing>;

// The one way both session state machines emit a datagram: serialised,
// sealed under `key` when set (envelope session id and sequence as given,
// see EncodeDatagram in datagram.h), queued for `to` and counted as sent.
void QueueDatagram(const wire::Datagram& message, const SessionKey* key, Direction dir,
                   uint64_t seal_session_id, uint64_t seal_sequence, const PeerAddress& to,
                   Outbox* out, Counters* counters);

struct DecodedDatagram;  // datagram.h

// The last check both session state machines make on a datagram of their
// open session, after its session id matched: a sealed one's envelope
// sequence must be new to `window` (security.md, "Replay protection") or it
// is dropped and counted as kReplay; a new one is marked only now, after
// its tag verified. Counts a datagram that passes as received. True = use it.
bool AcceptInSession(const DecodedDatagram& datagram, ReplayWindow* window, Counters* counters);

enum class SessionEventKind {
  kConnected,       // a session opened (both roles)
  kPeerLost,        // no datagram from the peer for peer_timeout_us
  kRejectedByPeer,  // sender: the receiver sent Reject (detail = reason)
  kHelloRefused,    // receiver: we refused a Hello (detail = reason)
  kClosedByPeer,    // the peer sent Bye (detail = reason)
  kPeerRestarted,   // receiver: same peer, new client nonce → new session
  // The two sides' passphrases differ (or one side has none): the receiver
  // could not open a Hello (peer = the sender), or the sender got a
  // KeyMismatch for one of its Hellos (peer = the receiver). Detail says
  // which side has which. Rate-limited (receiver_session.h).
  kKeyMismatch,
  // Receiver: datagrams from another address while in a session were
  // refused (peer = the refused address). Rate-limited.
  kWrongPeer,
  // Sender: the appearance transfer settled (detail: delivered, the
  // receiver had it, or it takes none).
  kAppearance,
};

const char* SessionEventName(SessionEventKind kind);

struct SessionEvent {
  SessionEventKind kind;
  uint64_t session_id = 0;
  PeerAddress peer;
  std::string detail;  // sanitised for logs
};

// "connected to 127.0.0.1:5004 (session 1a2b...)" etc.
std::string DescribeEvent(const SessionEvent& event);

// The status line a program prints for an event, naming the peer's address
// and without the session id: "key mismatch with 127.0.0.1:5005: the
// receiver cannot open our Hello: the passphrases differ".
std::string EventLine(const SessionEvent& event);

}  // namespace mimic
