#include "common/audio/voice_encoder.h"

#include <gtest/gtest.h>

#include "tests/common/audio/speech_signal.h"

namespace mimic {
namespace {

TEST(VoiceEncoder, AnyRunOfSamplesBecomesNumberedTimedFrames) {
  auto enc = VoiceEncoder::Create(AudioMode::kCodec2_1300);
  ASSERT_TRUE(enc.ok());
  const std::vector<int16_t> pcm = Syllables(8000, 1.0);
  std::vector<EncodedAudio> out;
  // Odd-sized pushes, as a sound card delivers them: 100 samples = 12.5 ms.
  for (size_t at = 0; at + 100 <= pcm.size(); at += 100) {
    auto frames = (*enc)->Push(pcm.data() + at, 100, 1'000'000 + static_cast<Micros>(at) * 125);
    out.insert(out.end(), frames.begin(), frames.end());
  }
  ASSERT_EQ(out.size(), 25u);  // 1 s of 40 ms frames
  for (size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out[i].first_frame, i);
    EXPECT_EQ(out[i].frame_count, 1u);
    EXPECT_EQ(out[i].capture_time_us, 1'000'000 + static_cast<Micros>(i) * 40'000);
    EXPECT_EQ(out[i].payload.size(), 7u);
  }
}

TEST(VoiceEncoder, OpusFramesCarryTheirLengthByte) {
  auto enc = VoiceEncoder::Create(AudioMode::kOpus, 8000);
  ASSERT_TRUE(enc.ok());
  const std::vector<int16_t> pcm = Syllables(16000, 0.1);
  auto out = (*enc)->Push(pcm.data(), pcm.size(), 0);
  ASSERT_EQ(out.size(), 5u);
  for (const EncodedAudio& a : out) {
    EXPECT_TRUE(UnpackAudioFrames(AudioMode::kOpus, a.payload, 1).ok());
  }
}

}  // namespace
}  // namespace mimic
