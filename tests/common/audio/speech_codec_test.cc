#include "common/audio/speech_codec.h"

#include <gtest/gtest.h>

#include <cstdlib>

#include "tests/common/audio/speech_signal.h"

namespace mimic {
namespace {

constexpr double kMinEnvelopeCorrelation = 0.8;  // issue 19's bar after the codec

std::vector<int16_t> RoundTrip(AudioMode mode, const std::vector<int16_t>& in) {
  auto enc = CreateSpeechEncoder(mode);
  auto dec = CreateSpeechDecoder(mode);
  EXPECT_TRUE(enc.ok()) << enc.status().message();
  EXPECT_TRUE(dec.ok()) << dec.status().message();
  const int n = GetAudioModeInfo(mode).frame_samples;
  std::vector<int16_t> out;
  for (size_t at = 0; at + n <= in.size(); at += n) {
    const std::string frame = (*enc)->Encode(in.data() + at);
    auto pcm = (*dec)->Decode(frame);
    EXPECT_TRUE(pcm.ok()) << pcm.status().message();
    if (pcm.ok()) out.insert(out.end(), pcm->begin(), pcm->end());
  }
  return out;
}

class EveryMode : public testing::TestWithParam<AudioMode> {};

TEST_P(EveryMode, SyllablesSurviveTheCodec) {
  const AudioModeInfo& info = GetAudioModeInfo(GetParam());
  const std::vector<int16_t> in = Syllables(info.sample_rate, 3.0);
  const std::vector<int16_t> out = RoundTrip(GetParam(), in);
  ASSERT_GE(out.size(), in.size() - info.frame_samples);
  const size_t window = info.sample_rate / 50;  // 20 ms
  EXPECT_GE(EnvelopeCorrelation(in, out, window, 5), kMinEnvelopeCorrelation) << info.name;
}

TEST_P(EveryMode, FramesAreTheSizeTheTableSays) {
  const AudioModeInfo& info = GetAudioModeInfo(GetParam());
  auto enc = CreateSpeechEncoder(GetParam());
  ASSERT_TRUE(enc.ok());
  const std::vector<int16_t> in = Syllables(info.sample_rate, 0.5);
  for (size_t at = 0; at + info.frame_samples <= in.size(); at += info.frame_samples) {
    const std::string f = (*enc)->Encode(in.data() + at);
    if (info.fixed_size) {
      EXPECT_EQ(static_cast<int>(f.size()), info.frame_bytes);
    } else {
      EXPECT_GT(f.size(), 0u);
      EXPECT_LE(static_cast<int>(f.size()), info.frame_bytes);
    }
  }
}

TEST_P(EveryMode, GarbageFramesAreRefusedOrDecodedNeverCrash) {
  auto dec = CreateSpeechDecoder(GetParam());
  ASSERT_TRUE(dec.ok());
  std::srand(7);
  for (int i = 0; i < 200; ++i) {
    std::string junk(std::rand() % 130, '\0');
    for (char& c : junk) c = static_cast<char>(std::rand());
    auto pcm = (*dec)->Decode(junk);
    if (pcm.ok()) {
      EXPECT_EQ(static_cast<int>(pcm->size()), GetAudioModeInfo(GetParam()).frame_samples);
    }
  }
  EXPECT_FALSE((*dec)->Decode("").ok());
}

TEST_P(EveryMode, PackedFramesUnpackToTheSameFrames) {
  const AudioModeInfo& info = GetAudioModeInfo(GetParam());
  auto enc = CreateSpeechEncoder(GetParam());
  ASSERT_TRUE(enc.ok());
  const std::vector<int16_t> in = Syllables(info.sample_rate, 0.2);
  std::vector<std::string> frames;
  for (int i = 0; i < 4; ++i) frames.push_back((*enc)->Encode(in.data() + i * info.frame_samples));
  const std::string payload = PackAudioFrames(GetParam(), frames);
  auto back = UnpackAudioFrames(GetParam(), payload, 4);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(*back, frames);
  EXPECT_FALSE(UnpackAudioFrames(GetParam(), payload, 5).ok()) << "truncated";
  EXPECT_FALSE(UnpackAudioFrames(GetParam(), payload, 3).ok()) << "trailing bytes";
  EXPECT_FALSE(UnpackAudioFrames(GetParam(), payload + "x", 4).ok()) << "trailing byte";
  EXPECT_FALSE(UnpackAudioFrames(GetParam(), payload, 0).ok());
  EXPECT_FALSE(UnpackAudioFrames(GetParam(), payload, kMaxAudioFramesPerBlock + 1).ok());
}

INSTANTIATE_TEST_SUITE_P(Modes, EveryMode,
                         testing::Values(AudioMode::kCodec2_3200, AudioMode::kCodec2_1600,
                                         AudioMode::kCodec2_1300, AudioMode::kCodec2_700C,
                                         AudioMode::kOpus),
                         [](const auto& p) { return std::string("m") + AudioModeName(p.param); });

TEST(Codec2Concealment, LostFramesRepeatFadingThenSilence) {
  const AudioMode mode = AudioMode::kCodec2_1300;
  const AudioModeInfo& info = GetAudioModeInfo(mode);
  auto enc = CreateSpeechEncoder(mode);
  auto dec = CreateSpeechDecoder(mode);
  ASSERT_TRUE(enc.ok() && dec.ok());
  const std::vector<int16_t> in = Syllables(info.sample_rate, 1.0, 0.5);  // voiced for 1 s
  std::vector<int16_t> last;
  for (int i = 0; i < 8; ++i) last = *(*dec)->Decode((*enc)->Encode(in.data() + i * info.frame_samples));
  auto energy = [](const std::vector<int16_t>& x) {
    double s = 0;
    for (int16_t v : x) s += static_cast<double>(v) * v;
    return s;
  };
  double prev = energy(last);
  ASSERT_GT(prev, 0);
  for (int k = 1; k <= kCodec2FadeFrames; ++k) {
    const double e = energy((*dec)->Conceal(""));
    EXPECT_GT(e, 0) << k;
    EXPECT_LT(e, prev) << k;
    prev = e;
  }
  EXPECT_EQ(energy((*dec)->Conceal("")), 0) << "silence after the fade";
}

TEST(OpusConcealment, ALostFrameIsRebuiltFromTheNextOnesFec) {
  const AudioModeInfo& info = GetAudioModeInfo(AudioMode::kOpus);
  auto enc = CreateSpeechEncoder(AudioMode::kOpus, 16000, 20);
  auto dec = CreateSpeechDecoder(AudioMode::kOpus);
  ASSERT_TRUE(enc.ok() && dec.ok());
  const std::vector<int16_t> in = Syllables(info.sample_rate, 2.0, 0.5);
  std::vector<std::string> frames;
  for (size_t at = 0; at + info.frame_samples <= in.size(); at += info.frame_samples)
    frames.push_back((*enc)->Encode(in.data() + at));
  double concealed = 0;
  for (size_t i = 0; i + 1 < 20; ++i) {
    if (i == 10) {
      for (int16_t v : (*dec)->Conceal(frames[i + 1])) concealed += std::abs(v);
    } else {
      ASSERT_TRUE((*dec)->Decode(frames[i]).ok());
    }
  }
  EXPECT_GT(concealed / info.frame_samples, 100) << "the lost frame is not silence";
}

TEST(SpeechCodec, OpusRatesOutsideTheRangeAreRefused) {
  EXPECT_FALSE(CreateSpeechEncoder(AudioMode::kOpus, kMinOpusBps - 1).ok());
  EXPECT_FALSE(CreateSpeechEncoder(AudioMode::kOpus, kMaxOpusBps + 1).ok());
  EXPECT_FALSE(CreateSpeechEncoder(AudioMode::kNone).ok());
}

TEST(AudioModes, NamesParseBackAndUnknownWireIdsAreRefused) {
  for (AudioMode m : {AudioMode::kCodec2_3200, AudioMode::kCodec2_1600, AudioMode::kCodec2_1300,
                      AudioMode::kCodec2_700C, AudioMode::kOpus}) {
    EXPECT_EQ(ParseAudioMode(AudioModeName(m)), m);
    EXPECT_EQ(AudioModeFromWire(static_cast<uint32_t>(m)), m);
  }
  EXPECT_EQ(ParseAudioMode("c2-1300"), AudioMode::kCodec2_1300);
  EXPECT_FALSE(ParseAudioMode("2400").has_value());
  EXPECT_FALSE(AudioModeFromWire(99).has_value());
}

}  // namespace
}  // namespace mimic
