#include "receiver/output/video_writer.h"

#include "receiver/output/fixed_rate_video.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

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
  auto v = FixedRateVideo::Open(path, {.width = 64, .height = 48, .fps = 25});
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
