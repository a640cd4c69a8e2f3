#include "receiver/playout/audio_playout.h"

#include <gtest/gtest.h>

#include "tests/common/audio/speech_signal.h"

namespace mimic {
namespace {

constexpr AudioMode kMode = AudioMode::kCodec2_1300;  // 40 ms frames, 320 samples
constexpr Micros kFrameUs = 40'000;
constexpr size_t kFrameSamples = 320;

// Coded frames of a voiced signal, so decoded output is not silence.
class Stream {
 public:
  Stream() : enc_(CreateSpeechEncoder(kMode).value()), pcm_(Syllables(8000, 4.0, 0.25)) {}
  EncodedAudio Block(uint32_t first, uint32_t count) {
    std::vector<std::string> frames;
    for (uint32_t i = 0; i < count; ++i)
      frames.push_back(enc_->Encode(pcm_.data() + ((first + i) % 90) * kFrameSamples));
    return {first, count, Micros{first} * kFrameUs, PackAudioFrames(kMode, frames)};
  }

 private:
  std::unique_ptr<SpeechEncoder> enc_;
  std::vector<int16_t> pcm_;
};

std::unique_ptr<AudioPlayout> Make() { return AudioPlayout::Create(kMode).value(); }

TEST(AudioPlayout, FramesPlayAtTheirCaptureTimePlusTheOffset) {
  Stream s;
  auto p = Make();
  p->Push(s.Block(0, 2), 100'000);  // transit 100 ms
  EXPECT_EQ(p->offset_us(), 100'000 + AudioPlayoutConfig{}.jitter_us);
  EXPECT_TRUE(p->Pull(159'999).empty());
  Micros at = 0;
  EXPECT_EQ(p->Pull(160'000, &at).size(), kFrameSamples);
  EXPECT_EQ(at, 160'000);
  EXPECT_EQ(p->Pull(200'000).size(), kFrameSamples);
  EXPECT_EQ(p->counters().audio_frames_played, 2u);
}

TEST(AudioPlayout, LostFramesAreConcealedAndCountedAndTheClockKeepsGoing) {
  Stream s;
  auto p = Make();
  p->Push(s.Block(0, 2), 100'000);
  p->Push(s.Block(4, 2), 260'000);  // 2 and 3 lost
  const std::vector<int16_t> out = p->Pull(160'000 + 5 * kFrameUs);
  EXPECT_EQ(out.size(), 6 * kFrameSamples) << "no gap in the output";
  EXPECT_EQ(p->counters().audio_frames_played, 4u);
  EXPECT_EQ(p->counters().audio_frames_concealed, 2u);
}

TEST(AudioPlayout, AFrameAfterItsTimeIsDroppedAsLate) {
  Stream s;
  auto p = Make();
  p->Push(s.Block(0, 1), 100'000);
  p->Push(s.Block(2, 1), 100'000 + 2 * kFrameUs);
  (void)p->Pull(160'000 + 2 * kFrameUs);  // 0, concealed 1, 2
  p->Push(s.Block(1, 1), 400'000);
  EXPECT_EQ(p->counters().audio_frames_late, 1u);
  EXPECT_EQ(p->counters().audio_frames_concealed, 1u);
}

TEST(AudioPlayout, ACorruptBlockIsRefusedAndCounted) {
  Stream s;
  auto p = Make();
  EncodedAudio bad = s.Block(0, 2);
  bad.payload.pop_back();
  p->Push(bad, 100'000);
  EXPECT_EQ(p->counters().audio_blocks_refused, 1u);
  EXPECT_FALSE(p->active());
  EXPECT_TRUE(p->Pull(1'000'000).empty());
}

TEST(AudioPlayout, AStoppedStreamGoesIdleAndRestartsAtItsOwnTime) {
  Stream s;
  auto p = Make();
  p->Push(s.Block(0, 2), 100'000);
  const std::vector<int16_t> out = p->Pull(2'000'000);
  const size_t concealed = AudioPlayoutConfig{}.max_conceal_us / kFrameUs;
  EXPECT_EQ(out.size(), (2 + concealed) * kFrameSamples) << "concealment is bounded";
  EXPECT_FALSE(p->active());
  EXPECT_TRUE(p->Pull(3'000'000).empty());
  p->Push(s.Block(100, 2), 100 * kFrameUs + 100'000);
  EXPECT_TRUE(p->active());
  EXPECT_EQ(p->Pull(100 * kFrameUs + 160'000).size(), kFrameSamples);
}

TEST(AudioPlayout, FrameNumbersWrapAround) {
  Stream s;
  auto p = Make();
  EncodedAudio a = s.Block(0, 2), b = s.Block(2, 2);
  a.first_frame = 0xffffffffu - 1;
  b.first_frame = 0;
  p->Push(a, 100'000);
  p->Push(b, 180'000);
  EXPECT_EQ(p->Pull(160'000 + 3 * kFrameUs).size(), 4 * kFrameSamples);
  EXPECT_EQ(p->counters().audio_frames_played, 4u);
  EXPECT_EQ(p->counters().audio_frames_concealed, 0u);
}

}  // namespace
}  // namespace mimic
