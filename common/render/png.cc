#include "common/render/png.h"

#include <png.h>

#include <cstring>

#include "common/base/file.h"

namespace mimic {
namespace {

// Caps what a hostile PNG header can make us allocate (8k x 8k RGB).
constexpr png_uint_32 kMaxSide = 8192;

}  // namespace

StatusOr<std::string> EncodePng(const RgbImage& image) {
  if (image.empty()) return InvalidArgument("cannot encode an empty image as PNG");
  if (image.bytes.size() != static_cast<size_t>(image.width) * image.height * 3) {
    return InvalidArgument("image byte count does not match its " + std::to_string(image.width) +
                           "x" + std::to_string(image.height) + " size");
  }
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  const png_int_32 stride = image.width * 3;
  // First call sizes the output, second fills it.
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&png, nullptr, &size, 0, image.bytes.data(), stride, nullptr)) {
    std::string message = png.message;
    png_image_free(&png);
    return Internal("PNG encoding failed: " + message);
  }
  std::string out(size, '\0');
  if (!png_image_write_to_memory(&png, out.data(), &size, 0, image.bytes.data(), stride,
                                 nullptr)) {
    std::string message = png.message;
    png_image_free(&png);
    return Internal("PNG encoding failed: " + message);
  }
  out.resize(size);
  return out;
}

StatusOr<RgbImage> DecodePng(std::string_view bytes) {
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&png, bytes.data(), bytes.size())) {
    std::string message = png.message;
    png_image_free(&png);
    return Corrupt("not a readable PNG: " + message);
  }
  if (png.width == 0 || png.height == 0 || png.width > kMaxSide || png.height > kMaxSide) {
    const std::string size = std::to_string(png.width) + "x" + std::to_string(png.height);
    png_image_free(&png);
    return Corrupt("PNG size " + size + " outside 1.." + std::to_string(kMaxSide));
  }
  png.format = PNG_FORMAT_RGB;
  RgbImage image(static_cast<int>(png.width), static_cast<int>(png.height));
  png_color black{0, 0, 0};
  if (!png_image_finish_read(&png, &black, image.bytes.data(), image.width * 3, nullptr)) {
    std::string message = png.message;
    png_image_free(&png);
    return Corrupt("PNG decoding failed: " + message);
  }
  return image;
}

Status WritePng(const std::string& path, const RgbImage& image) {
  auto png = EncodePng(image);
  if (!png.ok()) return png.status().WithContext(path);
  return WriteFileAtomic(path, *png);
}

StatusOr<RgbImage> ReadPng(const std::string& path) {
  auto bytes = ReadFile(path);
  if (!bytes.ok()) return bytes.status();
  auto image = DecodePng(*bytes);
  if (!image.ok()) return image.status().WithContext(path);
  return image;
}

}  // namespace mimic
