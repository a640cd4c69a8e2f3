#include "common/render/image.h"

#include <algorithm>
#include <cstring>

#include "common/base/status.h"

namespace mimic {

RgbImage::RgbImage(int w, int h, Rgb fill) : width(w), height(h) {
  MIMIC_CHECK(w >= 0 && h >= 0);
  bytes.resize(static_cast<size_t>(w) * static_cast<size_t>(h) * 3);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    bytes[i] = fill.r;
    bytes[i + 1] = fill.g;
    bytes[i + 2] = fill.b;
  }
}

void Paste(const RgbImage& src, int x, int y, RgbImage* dst) {
  const int x0 = std::max(0, x), y0 = std::max(0, y);
  const int x1 = std::min(dst->width, x + src.width), y1 = std::min(dst->height, y + src.height);
  if (x0 >= x1 || y0 >= y1) return;
  const size_t row_bytes = static_cast<size_t>(x1 - x0) * 3;
  for (int row = y0; row < y1; ++row) {
    std::memcpy(&dst->bytes[dst->offset(x0, row)], &src.bytes[src.offset(x0 - x, row - y)],
                row_bytes);
  }
}

void FillRect(int x, int y, int w, int h, Rgb c, RgbImage* dst) {
  const int x0 = std::max(0, x), y0 = std::max(0, y);
  const int x1 = std::min(dst->width, x + w), y1 = std::min(dst->height, y + h);
  for (int row = y0; row < y1; ++row) {
    for (int col = x0; col < x1; ++col) dst->set(col, row, c);
  }
}

}  // namespace mimic
