// Datagram decoding and encoding: the one place where received bytes become
// a wire::Datagram. Every length, count and value is checked against
// wire_limits.h before anything else looks at the message; with a key, the
// datagram must be a Sealed envelope whose tag verifies (crypto.h) and whose
// plaintext is itself a valid, non-Sealed Datagram.
//
// What this does NOT check (it needs session state, see sender_session.h
// and receiver_session.h): the peer address, the session id and the replay
// window.
//
// Thread-safety: free functions on values; safe from any thread.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "common/audio/audio_mode.h"
#include "common/audio/audio_types.h"
#include "common/codec/codec_types.h"
#include "common/transport/counters.h"
#include "common/transport/crypto.h"
#include "proto/mimic/wire.pb.h"

namespace mimic {

// What an open session knows that its compact FramePackets (v5) leave out
// (docs/wire-format.md, "Compact FramePacket"): the session id (keyed: the
// AEAD's; unkeyed the packet carries it and must match), the granted audio
// mode (a block's frame count follows from its length), and the clock the
// 16-bit times are read around.
struct CompactContext {
  uint64_t session_id = 0;
  AudioMode audio_mode = AudioMode::kNone;
  // The sender's clock now, as the receiver estimates it (the Hello's send
  // time plus the receiver's time since): times are the nearest to it.
  Micros expected_sender_time_us = 0;
};

// Where a compact FramePacket's bytes go (EncodeFramePacket; bytes, not
// counting IP/UDP headers). The parts add up to the datagram's size.
struct CompactParts {
  int kind = 0;            // the kind byte (sealed: the clear marker and the kind inside)
  int session = 0;         // unkeyed: the session id (8); sealed: the sequence varint
  int seal_tag = 0;        // sealed: the Poly1305 tag (16)
  int time = 0;            // the packet's 16-bit capture time
  int face_header = 0;     // each bundle's frame number, count byte, interval, length
                           // (repeated bundles: also their time)
  int payload_length = 0;  // of those, the length varints (none in a packet's last bundle)
  int face_payload = 0;    // the codec bitstream, main bundle
  int redundant_payload = 0;
  int audio_header = 0;  // frame number and time offset
  int audio_payload = 0;
};

struct DecodedDatagram {
  wire::Datagram message;  // validated, never a Sealed
  bool sealed = false;
  uint64_t seal_session_id = 0;  // the envelope's, when sealed
  uint64_t seal_sequence = 0;
  bool compact = false;  // it came in the compact framing (v5)
  // kWrongSession on an unkeyed compact packet: the session id it named
  // (a receiver that restarted answers it with a Bye).
  uint64_t unknown_session_id = 0;
  // Set when decoding failed as kAuthFailed on a Hello this side cannot
  // open (sealed under another key or while we have none, or plaintext
  // while we have one): what a KeyMismatch reply echoes (wire.proto). 0
  // for any other datagram, including sealed session packets that fail.
  uint64_t unopened_hello_echo = 0;
};

// Decodes one received datagram travelling in direction `dir`. `key` null =
// no key configured (a Sealed datagram is then refused as kAuthFailed: we
// cannot check it). Returns the reason when the datagram must be dropped.
// A KeyMismatch is the one message accepted in clear with a key (it cannot
// be sealed: the two sides share no key).
// A compact FramePacket (its first byte's low three bits 111, which no
// protobuf tag has) needs `compact`, the open session's context: without
// it the packet is kWrongSession.
std::optional<RejectReason> DecodeDatagram(std::string_view bytes, const SessionKey* key,
                                           Direction dir, DecodedDatagram* out,
                                           const CompactContext* compact = nullptr);

// True when `bytes` is in the compact framing (not a protobuf Datagram).
bool IsCompactFramePacket(std::string_view bytes);

// The compact datagram (v5) of a validated FramePacket of session
// `session_id`: sealed under `key` with `sequence` when a key is set, else
// with the session id in clear. Times go out as milliseconds modulo 2^16,
// frame numbers whole, as varints. `parts`, when set, gets each part's size.
std::string EncodeFramePacket(const wire::FramePacket& packet, const SessionKey* key,
                              uint64_t session_id, uint64_t sequence,
                              CompactParts* parts = nullptr);

// The value nearest `reference` whose low `bits` bits are `low` (RTP-style
// extension of a truncated counter).
int64_t ExtendTruncated(int64_t reference, uint64_t low, int bits);

// Checks the fields of a non-Sealed message against the maxima.
std::optional<RejectReason> ValidateMessage(const wire::Datagram& message);

// Serialises `message`, sealed when `key` is set (envelope session id and
// sequence as given). The result is at most kMaxDatagramBytes when the
// message itself passed ValidateMessage.
std::string EncodeDatagram(const wire::Datagram& message, const SessionKey* key, Direction dir,
                           uint64_t seal_session_id, uint64_t seal_sequence);

// The frame spacing a Hello's capture rate implies, rounded to whole
// microseconds (30000 mHz -> 33333 us); 0 for a rate of 0. A FramePacket
// spaced so leaves frame_interval_us out (wire.proto, v2).
uint32_t NominalFrameIntervalUs(uint32_t frame_rate_millihz);

// FramePacket <-> EncodedBundle (the packet's session id aside).
// `nominal_interval_us` is NominalFrameIntervalUs of the session's Hello:
// the sender omits an interval equal to it, the receiver fills an absent one
// in with it. 0 = no nominal: the interval is always sent.
EncodedBundle BundleFromPacket(const wire::FramePacket& packet, uint32_t nominal_interval_us);
void FillPacketFromBundle(const EncodedBundle& bundle, wire::FramePacket* packet,
                          uint32_t nominal_interval_us = 0);
// The whole FramePacket datagram a session sends for `bundle` (what
// SenderSession::SendBundle queues before sealing), for the bitrate tool's
// wire accounting.
wire::Datagram FramePacketDatagram(const EncodedBundle& bundle, uint64_t session_id,
                                   uint32_t nominal_interval_us);
// Checks a bundle the app wants to send against the same maxima.
Status ValidateBundle(const EncodedBundle& bundle);

// FramePacket.audio <-> EncodedAudio (voice). AttachAudio sets the
// packet's capture time to the audio's when it carries no face frames, so
// the offset is then 0 and costs nothing. The packet must be validated.
EncodedAudio AudioFromPacket(const wire::FramePacket& packet);
void AttachAudio(const EncodedAudio& audio, wire::FramePacket* packet);
Status ValidateAudioBlock(const EncodedAudio& audio);

// Printable ASCII copy of a peer-supplied string, for log lines.
std::string SanitizeForLog(std::string_view text);

}  // namespace mimic
