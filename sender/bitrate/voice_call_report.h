// What a whole call costs on the wire, face and voice (issue 19): the
// recording's face bundles and a speech WAV's coded frames, pushed at the
// times a live sender would push them into a real SenderSession (opened
// against a ReceiverSession in memory), and every datagram it sends
// counted as
//   face     the face codec payload,
//   voice    the speech codec payload,
//   framing  everything else: the compact framing's kind byte, session id
//            (sealed: sequence and tag), time, face and audio headers
//            (VoiceFramingParts, wire v5), and 28 bytes of IPv4+UDP headers
//            a datagram (IPv6: 48);
// keepalives and the handshake are left out, as in the face's rows.
// The frames are re-timed at the recording's nominal rate, as a camera
// delivers them. A face bundle is pushed when its last frame has been
// captured (one frame interval after its capture time), a speech frame
// when its last sample has (one frame after its first); the session's
// 20 ms timer runs between.
// The WAV is looped to cover the recording.
//
// Units: kbit/s (1000 bit/s), seconds. Thread-safety: a free function.
#pragma once

#include "common/audio/audio_mode.h"
#include "common/audio/audio_types.h"
#include "common/codec/motor_codec.h"
#include "common/codec/motor_recording.h"

namespace mimic {

struct VoiceCallOptions {
  AudioMode mode = AudioMode::kCodec2_1300;
  int opus_bps = 12000;
  Micros audio_packet_us = 80'000;
};

// Mean bytes a datagram by part of the compact framing (datagram.h's
// CompactParts), IP/UDP headers aside. The two payloads are not framing.
struct VoiceFramingParts {
  double kind = 0, session = 0, seal_tag = 0, time = 0, face_header = 0, audio_header = 0;
  double redundant_payload = 0;  // earlier bundles repeated (loss protection; 0 without loss)
};

struct VoiceCallReport {
  AudioMode mode = AudioMode::kNone;
  double duration_s = 0;
  int64_t datagrams = 0;
  double packets_per_s = 0;
  double shared_fraction = 0;  // datagrams carrying both face and voice
  double face_kbps = 0, voice_kbps = 0;
  double framing_kbps_ipv4 = 0, framing_kbps_ipv6 = 0, sealed_framing_kbps_ipv4 = 0;
  double wire_kbps_ipv4 = 0, wire_kbps_ipv6 = 0, sealed_wire_kbps_ipv4 = 0;
  VoiceFramingParts parts, sealed_parts;  // per datagram
};

// kInvalidArgument when the WAV's rate is not the mode's or it is empty.
StatusOr<VoiceCallReport> MeasureVoiceCall(const MotorRecording& recording,
                                           const MotorCodecConfig& config, const PcmAudio& speech,
                                           const VoiceCallOptions& options);

}  // namespace mimic
