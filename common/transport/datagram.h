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

#include "common/audio/audio_types.h"
#include "common/codec/codec_types.h"
#include "common/transport/counters.h"
#include "common/transport/crypto.h"
#include "proto/mimic/wire.pb.h"

namespace mimic {

struct DecodedDatagram {
  wire::Datagram message;  // validated, never a Sealed
  bool sealed = false;
  uint64_t seal_session_id = 0;  // the envelope's, when sealed
  uint64_t seal_sequence = 0;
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
std::optional<RejectReason> DecodeDatagram(std::string_view bytes, const SessionKey* key,
                                           Direction dir, DecodedDatagram* out);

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
