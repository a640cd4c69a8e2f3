// Maxima every received datagram is checked against before any field is
// used (docs/wire-format.md lists them with their reasons). Sizes are bytes,
// times microseconds, rates millihertz.
//
// Thread-safety: constants.
#pragma once

#include <cstddef>
#include <cstdint>

#include "common/audio/audio_mode.h"
#include "common/codec/codec_types.h"

namespace mimic {

// The codec's bundle limits (codec_types.h) are the FramePacket's: a bundle
// the encoder may emit always fits a datagram.
inline constexpr size_t kMaxPayloadBytes = kMaxBundlePayloadBytes;   // 1200
inline constexpr uint32_t kMaxFramesPerPacket = kMaxFramesPerBundle;  // 30 (1 s at 30 fps)
// The largest datagram we send or accept: a maximal FramePacket (about 50
// bytes of fields around its payload) sealed (about 45 more bytes of
// envelope and tag), rounded up. With 48 bytes of IPv6+UDP headers that is
// 1368 bytes on the wire, inside a 1500-byte Ethernet MTU, so packets are
// not fragmented on ordinary paths (typical bundles are 20-100 bytes).
// Anything longer is dropped as oversized before it is parsed.
inline constexpr size_t kMaxDatagramBytes = 1320;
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
// Earlier bundles a FramePacket may repeat (FramePacket.redundant).
inline constexpr int kMaxRedundantBundles = 3;
// A Challenge cookie (Hello.cookie, Challenge.cookie): 128-bit keyed BLAKE2b.
inline constexpr size_t kCookieBytes = 16;
// Voice (FramePacket.audio): at most kMaxAudioFramesPerBlock frames and
// kMaxAudioBlockBytes (audio_mode.h), its first sample within 10 s of the
// face frames it rides with (a sender holds either at most a packet time).
inline constexpr int64_t kMaxAudioOffsetUs = 10'000'000;
// Poly1305 tag appended to every sealed plaintext.
inline constexpr size_t kAeadTagBytes = 16;

}  // namespace mimic
