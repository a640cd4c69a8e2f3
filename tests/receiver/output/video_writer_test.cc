#include "receiver/output/video_writer.h"

#include "receiver/output/fixed_rate_video.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace mimic {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("mimic_vw_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

// Frame count of a video file as ffprobe decodes it.
int CountFrames(const std::string& path) {
  const std::string cmd = "ffprobe -v error -count_frames -select_streams v:0 "
                          "-show_entries stream=nb_read_frames -of csv=p=0 '" + path + "'";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return -1;
  std::array<char, 64> buf{};
  const bool read = std::fgets(buf.data(), buf.size(), p) != nullptr;
  ::pclose(p);
  return read ? std::atoi(buf.data()) : -1;
}

TEST(VideoWriterTest, WritesEveryFrameIntoAPlayableFile) {
  const std::string path = TempPath("ok.mp4");
  auto w = VideoWriter::Open(path, {.width = 64, .height = 48, .fps = 30});
  ASSERT_TRUE(w.ok()) << w.status().ToString();
  for (int i = 0; i < 12; ++i) {
    RgbImage frame(64, 48, Rgb{static_cast<uint8_t>(i * 20), 100, 50});
    ASSERT_TRUE((*w)->Write(frame).ok());
  }
  EXPECT_FALSE(std::filesystem::exists(path)) << "must appear only when complete";
  ASSERT_TRUE((*w)->Close().ok());
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_EQ(CountFrames(path), 12);
  std::filesystem::remove(path);
}

TEST(FixedRateVideoTest, AStalledRenderLeavesNoGapInTheFile) {
  const std::string path = TempPath("fixed.mp4");
  auto v = FixedRateVideo::Open(path, {.width = 64, .height = 48, .fps = 25},
                                FixedRateVideo::WhenBehind::kWait);
  ASSERT_TRUE(v.ok()) << v.status().ToString();
  constexpr Micros kPeriod = 40'000;
  // Renders at slots 0, 1 and 4 (rendering stalled over slots 2 and 3).
  for (const Micros t : {Micros{0}, kPeriod, 4 * kPeriod}) {
    ASSERT_TRUE((*v)->Add(RgbImage(64, 48, Rgb{static_cast<uint8_t>(t / 1000), 0, 0}), t).ok());
  }
  ASSERT_TRUE((*v)->Close().ok());
  EXPECT_EQ((*v)->frames_written(), 5);
  EXPECT_EQ((*v)->frames_repeated(), 2);
  EXPECT_EQ(CountFrames(path), 5) << "0.2 s of video for 0.2 s of rendering";
  std::filesystem::remove(path);
}

TEST(FixedRateVideoTest, ALiveVideoKeepsEverySlotWhileTheEncoderIsBehind) {
  const std::string path = TempPath("live.mp4");
  auto v = FixedRateVideo::Open(path, {.width = 64, .height = 48, .fps = 25},
                                FixedRateVideo::WhenBehind::kFold);
  ASSERT_TRUE(v.ok()) << v.status().ToString();
  constexpr Micros kPeriod = 40'000;
  // 40 renders, one a slot, handed over faster than ffmpeg starts: some
  // are dropped, never a slot.
  for (int k = 0; k < 40; ++k) {
    ASSERT_TRUE((*v)->Add(RgbImage(64, 48, Rgb{static_cast<uint8_t>(k * 6), 0, 0}), k * kPeriod)
                    .ok());
  }
  ASSERT_TRUE((*v)->Close().ok());
  EXPECT_EQ((*v)->frames_written(), 40);
  EXPECT_EQ((*v)->frames_repeated(), (*v)->renders_dropped()) << "a repeat only for a drop";
  EXPECT_EQ(CountFrames(path), 40) << "1.6 s of video for 1.6 s of rendering";
  std::filesystem::remove(path);
}

// The first frame of a video decoded to RGB by ffmpeg.
RgbImage DecodeFirstFrame(const std::string& path, int width, int height) {
  const std::string cmd = "ffmpeg -v error -i '" + path +
                          "' -frames:v 1 -f rawvideo -pix_fmt rgb24 -";
  RgbImage image(width, height);
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return {};
  const size_t read = std::fread(image.bytes.data(), 1, image.bytes.size(), p);
  ::pclose(p);
  return read == image.bytes.size() ? image : RgbImage();
}

TEST(VideoWriterTest, ConvertsToTheLimitedRangeBt601ColoursOfAnUntaggedStream) {
  std::vector<uint8_t> yuv;
  RgbToYuv420(RgbImage(4, 2, Rgb{255, 0, 0}), &yuv);
  ASSERT_EQ(yuv.size(), 12u) << "8 luma, 2 + 2 chroma";
  EXPECT_EQ(yuv[0], 82);
  EXPECT_EQ(yuv[8], 90);
  EXPECT_EQ(yuv[10], 240);
  RgbToYuv420(RgbImage(2, 2, Rgb{255, 255, 255}), &yuv);
  EXPECT_EQ((std::vector<uint8_t>{235, 235, 235, 235, 128, 128}), yuv);
  RgbToYuv420(RgbImage(2, 2, Rgb{0, 0, 0}), &yuv);
  EXPECT_EQ((std::vector<uint8_t>{16, 16, 16, 16, 128, 128}), yuv);
}

TEST(VideoWriterTest, ColoursAndRepeatsSurviveTheFile) {
  const std::string path = TempPath("colour.mp4");
  auto w = VideoWriter::Open(path, {.width = 64, .height = 48, .fps = 30});
  ASSERT_TRUE(w.ok()) << w.status().ToString();
  EXPECT_EQ((*w)->Repeat().code(), StatusCode::kInternal) << "nothing to repeat yet";
  const Rgb colour{200, 120, 60};
  ASSERT_TRUE((*w)->Write(RgbImage(64, 48, colour)).ok());
  for (int i = 0; i < 5; ++i) ASSERT_TRUE((*w)->Repeat().ok());
  EXPECT_EQ((*w)->frames_written(), 6);
  ASSERT_TRUE((*w)->Close().ok());
  EXPECT_EQ(CountFrames(path), 6);
  const RgbImage decoded = DecodeFirstFrame(path, 64, 48);
  ASSERT_FALSE(decoded.empty());
  const Rgb c = decoded.at(32, 24);
  EXPECT_NEAR(c.r, colour.r, 4);
  EXPECT_NEAR(c.g, colour.g, 4);
  EXPECT_NEAR(c.b, colour.b, 4);
  std::filesystem::remove(path);
}

TEST(VideoWriterTest, WrongFrameSizeIsRefused) {
  const std::string path = TempPath("size.mp4");
  auto w = VideoWriter::Open(path, {.width = 64, .height = 48});
  ASSERT_TRUE(w.ok());
  EXPECT_EQ((*w)->Write(RgbImage(32, 32)).code(), StatusCode::kInvalidArgument);
}

TEST(VideoWriterTest, AbandonedWriterLeavesNoFile) {
  const std::string path = TempPath("abandon.mp4");
  {
    auto w = VideoWriter::Open(path, {.width = 64, .height = 48});
    ASSERT_TRUE(w.ok());
    ASSERT_TRUE((*w)->Write(RgbImage(64, 48)).ok());
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::temp_directory_path())) {
    EXPECT_EQ(e.path().filename().string().find(".tmp." + std::to_string(::getpid()) + ".mimic_vw_"),
              std::string::npos);
  }
}

TEST(VideoWriterTest, OddSizesAndBadRatesAreRefused) {
  EXPECT_EQ(VideoWriter::Open(TempPath("odd.mp4"), {.width = 63, .height = 48}).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(VideoWriter::Open(TempPath("fps.mp4"), {.width = 64, .height = 48, .fps = 0})
                .status().code(),
            StatusCode::kInvalidArgument);
}

TEST(VideoWriterTest, UnwritableDirectoryFailsAtClose) {
  auto w = VideoWriter::Open("/nonexistent-dir/x.mp4", {.width = 64, .height = 48});
  ASSERT_TRUE(w.ok());
  (void)(*w)->Write(RgbImage(64, 48));
  EXPECT_FALSE((*w)->Close().ok());
}

}  // namespace
}  // namespace mimic
