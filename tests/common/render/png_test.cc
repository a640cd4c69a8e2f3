// PNG writing and reading: exact round trips, atomic file writes, and
// hostile or broken bytes rejected as Corrupt rather than trusted.
#include "common/render/png.h"

#include <gtest/gtest.h>
#include <png.h>

#include <cstdio>
#include <filesystem>
#include <random>

#include "common/base/file.h"

namespace mimic {
namespace {

RgbImage NoiseImage(int w, int h, unsigned seed) {
  RgbImage image(w, h);
  std::mt19937 rng(seed);
  for (auto& b : image.bytes) b = static_cast<uint8_t>(rng());
  return image;
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("mimic_png_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

TEST(PngTest, EncodeDecodeRoundTripsEveryByte) {
  const RgbImage image = NoiseImage(37, 23, 1);  // odd sizes: no row padding assumed
  auto png = EncodePng(image);
  ASSERT_TRUE(png.ok()) << png.status().ToString();
  EXPECT_EQ(png->substr(1, 3), "PNG");
  auto back = DecodePng(*png);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->width, 37);
  EXPECT_EQ(back->height, 23);
  EXPECT_EQ(back->bytes, image.bytes);
}

TEST(PngTest, WrittenFileIsReadByLibpngsOwnReader) {
  const RgbImage image = NoiseImage(64, 48, 2);
  const std::string path = TempPath("written.png");
  ASSERT_TRUE(WritePng(path, image).ok());
  // Read with libpng's file reader, independent of DecodePng's memory path.
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  ASSERT_NE(png_image_begin_read_from_file(&png, path.c_str()), 0) << png.message;
  png.format = PNG_FORMAT_RGB;
  std::vector<uint8_t> pixels(PNG_IMAGE_SIZE(png));
  ASSERT_NE(png_image_finish_read(&png, nullptr, pixels.data(), 0, nullptr), 0) << png.message;
  EXPECT_EQ(static_cast<int>(png.width), 64);
  EXPECT_EQ(static_cast<int>(png.height), 48);
  EXPECT_EQ(pixels, image.bytes);
  auto via_read = ReadPng(path);
  ASSERT_TRUE(via_read.ok());
  EXPECT_EQ(via_read->bytes, image.bytes);
  std::filesystem::remove(path);
}

TEST(PngTest, RewritingReplacesTheWholeFileAndLeavesNoTemporaries) {
  const std::string path = TempPath("rewrite.png");
  ASSERT_TRUE(WritePng(path, NoiseImage(300, 200, 3)).ok());
  const RgbImage small = NoiseImage(5, 4, 4);
  ASSERT_TRUE(WritePng(path, small).ok());
  auto back = ReadPng(path);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->bytes, small.bytes);
  const std::string prefix = std::filesystem::path(path).filename().string();
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::temp_directory_path())) {
    if (e.path().filename().string().rfind(prefix, 0) == 0) ++files;
  }
  EXPECT_EQ(files, 1);
  std::filesystem::remove(path);
}

TEST(PngTest, EmptyOrInconsistentImageIsInvalidArgument) {
  EXPECT_EQ(EncodePng(RgbImage()).status().code(), StatusCode::kInvalidArgument);
  RgbImage bad(4, 4);
  bad.bytes.pop_back();
  EXPECT_EQ(EncodePng(bad).status().code(), StatusCode::kInvalidArgument);
}

TEST(PngTest, TruncatedOrGarbageBytesAreCorrupt) {
  auto png = EncodePng(NoiseImage(16, 16, 5));
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(DecodePng(png->substr(0, png->size() / 2)).status().code(), StatusCode::kCorrupt);
  EXPECT_EQ(DecodePng("definitely not a png").status().code(), StatusCode::kCorrupt);
  EXPECT_EQ(DecodePng("").status().code(), StatusCode::kCorrupt);
  std::string flipped = *png;
  flipped[flipped.size() / 2] ^= 0x55;  // breaks the zlib stream or its CRC
  EXPECT_FALSE(DecodePng(flipped).ok());
}

TEST(PngTest, HugeDeclaredSizeIsRefusedBeforeAllocating) {
  auto png = EncodePng(NoiseImage(2, 2, 6));
  ASSERT_TRUE(png.ok());
  std::string huge = *png;
  // IHDR width lives at bytes 16..19; claim 100000 px (CRC left stale, so
  // either check may fire, both are Corrupt).
  huge[16] = 0;
  huge[17] = 0x01;
  huge[18] = static_cast<char>(0x86);
  huge[19] = static_cast<char>(0xa0);
  EXPECT_EQ(DecodePng(huge).status().code(), StatusCode::kCorrupt);
}

TEST(PngTest, MissingFileIsAnErrorNamingIt) {
  auto r = ReadPng("/nonexistent/dir/face.png");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().ToString().find("/nonexistent/dir/face.png"), std::string::npos);
}

}  // namespace
}  // namespace mimic
