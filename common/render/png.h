// PNG encoding and decoding of RgbImage through libpng's simplified API
// (png_image_*), which reports errors as return values, so no setjmp crosses
// our C++ frames. Files are written with WriteFileAtomic: a reader sees the
// old PNG or the complete new one.
//
// Thread-safety: reentrant.
#pragma once

#include <string>
#include <string_view>

#include "common/base/status.h"
#include "common/render/image.h"

namespace mimic {

// The PNG bytes of `image` (8-bit RGB). InvalidArgument for an empty image
// or one whose byte count does not match its size.
StatusOr<std::string> EncodePng(const RgbImage& image);

// Decodes PNG bytes of any colour type into 8-bit RGB (alpha is composited
// on black; grey is expanded). Corrupt for anything libpng rejects.
StatusOr<RgbImage> DecodePng(std::string_view bytes);

// EncodePng + WriteFileAtomic.
Status WritePng(const std::string& path, const RgbImage& image);

// ReadFile + DecodePng; errors carry the path.
StatusOr<RgbImage> ReadPng(const std::string& path);

}  // namespace mimic
