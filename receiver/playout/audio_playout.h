// AudioPlayout: the receiver's speech playout (voice, issue 19). Blocks of
// coded frames go in as they arrive; decoded samples come out on the
// playout clock, each frame at
//     play time = capture time + offset,
//     offset    = the fastest recent block's transit (arrival − capture of
//                 its first frame, over the last kTransitWindow blocks)
//                 + max(jitter_us, the 95th percentile of those blocks'
//                 transits above the fastest),
// so on a jittery path the allowance grows to let 95 % of blocks in on
// time, and shrinks back when the path calms;
// the same mapping the face uses (PlayoutPipeline), so the receiver can
// hold the face back to the audio's offset and play both in sync.
//
// Loss: a frame not here when it is due is concealed by its decoder (Opus
// PLC, or FEC from the next frame when that has arrived; Codec2 repeat and
// fade), and counted; one arriving after its time is dropped as late. A
// corrupt block (it does not unpack in the mode) is dropped and counted;
// a frame that will not decode is concealed. The stream is idle when
// nothing arrived for max_conceal_us beyond the newest frame: no output,
// nothing counted; the next block starts it again at its own time.
//
// Units: microseconds, 16-bit samples at the mode's rate.
// Thread-safety: none (the app's voice output adds a lock).
#pragma once

#include <deque>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/audio/audio_types.h"
#include "common/audio/speech_codec.h"
#include "common/transport/counters.h"

namespace mimic {

struct AudioPlayoutConfig {
  Micros jitter_us = 60'000;        // least allowance beyond the fastest transit
  Micros max_conceal_us = 200'000;  // concealment before the stream goes idle
};

class AudioPlayout {
 public:
  static constexpr size_t kTransitWindow = 64;  // blocks (≈5 s at 80 ms)
  static constexpr size_t kMaxFrames = 1024;    // held frames, a bound on memory

  // kInvalidArgument for kNone.
  static StatusOr<std::unique_ptr<AudioPlayout>> Create(AudioMode mode,
                                                        AudioPlayoutConfig config = {});

  void Push(const EncodedAudio& block, Micros arrival_us);
  // Every sample due by `now`, in order (empty when nothing is due or the
  // stream is idle). `first_play_us`, when set, receives the play time of
  // the first returned sample.
  std::vector<int16_t> Pull(Micros now, Micros* first_play_us = nullptr);
  // play time − capture time; 0 before the first block.
  Micros offset_us() const { return offset_; }
  // The offset the face needs to meet its sound: offset_us plus the
  // codec's onset delay (audio_mode.h); 0 before the first block.
  Micros face_offset_us() const {
    return offset_ == 0 ? 0 : offset_ + GetAudioModeInfo(mode_).onset_delay_us;
  }
  bool active() const { return playing_; }
  // A new session: frame numbers restart, the decoder too.
  void Reset();

  // audio_frames_played / _concealed / _late, and audio_blocks_refused for
  // blocks that did not unpack.
  const Counters& counters() const { return counters_; }
  AudioMode mode() const { return mode_; }

 private:
  AudioPlayout(AudioMode mode, AudioPlayoutConfig config, std::unique_ptr<SpeechDecoder> decoder);
  Micros CaptureOf(uint64_t frame) const;

  AudioMode mode_;
  AudioPlayoutConfig config_;
  std::unique_ptr<SpeechDecoder> decoder_;
  Micros frame_us_;
  // Frame numbers unwrapped to 64 bits around the first one seen.
  bool have_base_ = false;
  uint64_t base_frame_ = 0;
  Micros base_capture_ = 0;
  uint32_t last_wire_frame_ = 0;
  uint64_t last_unwrapped_ = 0;
  std::map<uint64_t, std::string> frames_;
  uint64_t newest_ = 0;
  bool playing_ = false;
  uint64_t next_ = 0;  // next frame to play
  std::deque<Micros> transits_;
  Micros offset_ = 0;
  Counters counters_;
};

}  // namespace mimic
