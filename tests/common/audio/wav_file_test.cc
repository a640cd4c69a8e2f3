#include "common/audio/wav_file.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "common/base/file.h"

namespace mimic {
namespace {

PcmAudio Ramp(int rate, int n) {
  PcmAudio a{.sample_rate = rate};
  for (int i = 0; i < n; ++i) a.samples.push_back(static_cast<int16_t>(i * 97 - 30000));
  return a;
}

TEST(WavFile, WrittenFileReadsBackExactly) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("wav_test_" + std::to_string(getpid()) + ".wav"))
          .string();
  const PcmAudio a = Ramp(8000, 613);
  ASSERT_TRUE(WriteWav(path, a).ok());
  auto b = ReadWav(path);
  std::remove(path.c_str());
  ASSERT_TRUE(b.ok()) << b.status().message();
  EXPECT_EQ(b->sample_rate, 8000);
  EXPECT_EQ(b->samples, a.samples);
}

TEST(WavFile, StereoIsAveragedToMono) {
  PcmAudio mono = Ramp(16000, 10);
  std::string wav = EncodeWav(mono);
  // Rewrite as stereo: each sample twice, with the second channel zero.
  std::string stereo = wav.substr(0, 44);
  stereo[22] = 2;
  for (int16_t s : mono.samples) {
    stereo.push_back(static_cast<char>(s & 0xff));
    stereo.push_back(static_cast<char>((s >> 8) & 0xff));
    stereo.append(2, '\0');
  }
  const uint32_t data = static_cast<uint32_t>(mono.samples.size() * 4);
  for (int i = 0; i < 4; ++i) stereo[40 + i] = static_cast<char>((data >> (8 * i)) & 0xff);
  auto b = ParseWav(stereo);
  ASSERT_TRUE(b.ok()) << b.status().message();
  ASSERT_EQ(b->samples.size(), mono.samples.size());
  for (size_t i = 0; i < mono.samples.size(); ++i) EXPECT_EQ(b->samples[i], mono.samples[i] / 2);
}

TEST(WavFile, StreamedDataSizeRunsToTheEnd) {
  std::string wav = EncodeWav(Ramp(8000, 50));
  for (int i = 0; i < 4; ++i) wav[40 + i] = static_cast<char>(0xff);
  auto b = ParseWav(wav);
  ASSERT_TRUE(b.ok()) << b.status().message();
  EXPECT_EQ(b->samples.size(), 50u);
}

TEST(WavFile, BadFilesAreOneClearErrorNotACrash) {
  const std::string good = EncodeWav(Ramp(8000, 50));
  EXPECT_FALSE(ParseWav("").ok());
  EXPECT_FALSE(ParseWav("RIFF").ok());
  EXPECT_FALSE(ParseWav(good.substr(0, 30)).ok()) << "fmt truncated";
  std::string float_wav = good;
  float_wav[20] = 3;  // IEEE float
  EXPECT_EQ(ParseWav(float_wav).status().code(), StatusCode::kUnsupported);
  std::string eight_bit = good;
  eight_bit[34] = 8;
  EXPECT_EQ(ParseWav(eight_bit).status().code(), StatusCode::kUnsupported);
  std::string huge_fmt = good;
  huge_fmt[16] = static_cast<char>(0xff), huge_fmt[17] = static_cast<char>(0xff);
  EXPECT_FALSE(ParseWav(huge_fmt).ok());
  // Every truncation and every single-byte corruption: refused or parsed.
  for (size_t n = 0; n < good.size(); ++n) (void)ParseWav(good.substr(0, n));
  for (size_t i = 0; i < 44; ++i) {
    std::string bad = good;
    bad[i] = static_cast<char>(bad[i] ^ 0xa5);
    (void)ParseWav(bad);
  }
  EXPECT_FALSE(ReadWav("/nonexistent/x.wav").ok());
}

}  // namespace
}  // namespace mimic
