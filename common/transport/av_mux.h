// AvMuxer: decides which face bundle and which speech frames share a
// datagram (voice, issue 19), so that voice costs one UDP header, not two.
//
//   audio   frames gather until audio_packet_us of them are pending (80 ms:
//           two Codec2 1300 frames, four Opus frames), then go out, with
//           the held face bundle if there is one;
//   face    a bundle waits at most audio_packet_us + kFaceSlackUs for audio
//           to ride with (the slack lets audio due at the same moment win
//           the tie, so the two still share a datagram);
//           a newer bundle pushes a held one out at once (with whatever
//           audio is pending), so the face is never delayed by more than
//           one audio packet time, and never stalls when audio stops;
//   stale   audio pending for 2 × audio_packet_us (the source paused) goes
//           out alone.
// A gap in audio frame numbers, or a block that would not fit
// kMaxAudioBlockBytes / kMaxAudioFramesPerBlock, sends the pending block
// first. Only the session (sender_session.h) drives it; the bitrate tool
// drives one too, to count the same datagrams.
//
// Times are microseconds on the caller's clock. Thread-safety: none.
#pragma once

#include <optional>
#include <vector>

#include "common/audio/audio_mode.h"
#include "common/audio/audio_types.h"
#include "common/codec/codec_types.h"

namespace mimic {

struct MuxedPacket {
  std::optional<EncodedBundle> face;
  std::optional<EncodedAudio> audio;
};

class AvMuxer {
 public:
  static constexpr Micros kFaceSlackUs = 20'000;  // one link tick

  AvMuxer(AudioMode mode, Micros audio_packet_us);

  void AddFace(EncodedBundle bundle, Micros now, std::vector<MuxedPacket>* out);
  // One or more consecutive frames of the mode.
  void AddAudio(const EncodedAudio& audio, Micros now, std::vector<MuxedPacket>* out);
  // Sends what waited too long (see above).
  void Poll(Micros now, std::vector<MuxedPacket>* out);
  // Everything pending, now (session end).
  void Flush(std::vector<MuxedPacket>* out);
  // Forgets everything pending (a new session).
  void Reset();
  // When Poll next has something to send (INT64_MAX: nothing held).
  Micros next_deadline() const;

 private:
  void Emit(std::vector<MuxedPacket>* out);
  Micros pending_audio_us() const;

  AudioMode mode_;
  Micros packet_us_;
  std::optional<EncodedBundle> face_;
  Micros face_since_ = 0;
  std::optional<EncodedAudio> audio_;
  Micros audio_since_ = 0;
};

}  // namespace mimic
