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
};

// Decodes one received datagram travelling in direction `dir`. `key` null =
// no key configured (a Sealed datagram is then refused as kAuthFailed: we
// cannot check it). Returns the reason when the datagram must be dropped.
std::optional<RejectReason> DecodeDatagram(std::string_view bytes, const SessionKey* key,
                                           Direction dir, DecodedDatagram* out);

// Checks the fields of a non-Sealed message against the maxima.
std::optional<RejectReason> ValidateMessage(const wire::Datagram& message);

// Serialises `message`, sealed when `key` is set (envelope session id and
// sequence as given). The result is at most kMaxDatagramBytes when the
// message itself passed ValidateMessage.
std::string EncodeDatagram(const wire::Datagram& message, const SessionKey* key, Direction dir,
                           uint64_t seal_session_id, uint64_t seal_sequence);

// FramePacket <-> EncodedBundle (the packet's session and sequence aside).
EncodedBundle BundleFromPacket(const wire::FramePacket& packet);
void FillPacketFromBundle(const EncodedBundle& bundle, wire::FramePacket* packet);
// Checks a bundle the app wants to send against the same maxima.
Status ValidateBundle(const EncodedBundle& bundle);

// Printable ASCII copy of a peer-supplied string, for log lines.
std::string SanitizeForLog(std::string_view text);

}  // namespace mimic
