// Maxima every received datagram is checked against before any field is
// used (docs/wire-format.md lists them with their reasons). Sizes are bytes,
// times microseconds, rates millihertz.
//
// Thread-safety: constants.
#pragma once

#include <cstddef>
#include <cstdint>

namespace mimic {

// The largest datagram we send or accept. 1200 bytes keeps a packet inside
// the IPv6 minimum MTU (1280) with its 48 bytes of IPv6+UDP headers, so no
// packet is ever fragmented; anything longer is dropped as oversized before
// it is parsed.
inline constexpr size_t kMaxDatagramBytes = 1200;
// Largest codec payload in one FramePacket (leaves room for the framing and
// for a Sealed envelope around it).
inline constexpr size_t kMaxPayloadBytes = 1024;
// Frames bundled into one FramePacket (64 frames = 2.1 s at 30 fps).
inline constexpr uint32_t kMaxFramesPerPacket = 64;
inline constexpr size_t kMaxPeerNameBytes = 64;
inline constexpr size_t kMaxReasonBytes = 128;
// Accepted nominal frame spacing: 1 kHz .. 1 Hz.
inline constexpr uint32_t kMinFrameIntervalUs = 1000;
inline constexpr uint32_t kMaxFrameIntervalUs = 1000000;
// Accepted capture rates in a Hello: 1 fps .. 1000 fps.
inline constexpr uint32_t kMinFrameRateMilliHz = 1000;
inline constexpr uint32_t kMaxFrameRateMilliHz = 1000000;
// Times on the wire are monotonic microseconds; anything above 2^62 (about
// 146 000 years of uptime) is corrupt and would overflow arithmetic later.
inline constexpr uint64_t kMaxWireTimeUs = uint64_t{1} << 62;
// Poly1305 tag appended to every sealed plaintext.
inline constexpr size_t kAeadTagBytes = 16;

}  // namespace mimic
