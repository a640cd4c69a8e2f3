#include "common/render/image.h"

#include <algorithm>
#include <cmath>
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

RgbaImage::RgbaImage(int w, int h, Rgb fill, uint8_t alpha) : width(w), height(h) {
  MIMIC_CHECK(w >= 0 && h >= 0);
  bytes.resize(static_cast<size_t>(w) * static_cast<size_t>(h) * 4);
  for (size_t i = 0; i < bytes.size(); i += 4) {
    bytes[i] = fill.r;
    bytes[i + 1] = fill.g;
    bytes[i + 2] = fill.b;
    bytes[i + 3] = alpha;
  }
}

namespace {

uint8_t Mix(uint8_t under, uint8_t over, int a) {
  return static_cast<uint8_t>((under * (255 - a) + over * a + 127) / 255);
}

// "Over" for straight alpha: the result's colour and coverage.
void Over(uint8_t* px, Rgb c, int a) {
  const int da = px[3];
  const int out_a = a + da * (255 - a) / 255;
  if (out_a == 0) return;
  for (int i = 0; i < 3; ++i) {
    const int src = i == 0 ? c.r : i == 1 ? c.g : c.b;
    px[i] = static_cast<uint8_t>((src * a + px[i] * da * (255 - a) / 255) / out_a);
  }
  px[3] = static_cast<uint8_t>(out_a);
}

// Coverage of pixel (px, py) by the rounded rectangle, 0..1 (one-pixel ramp).
float RoundedCoverage(int px, int py, int x, int y, int w, int h, int r) {
  const float cx = px + 0.5f, cy = py + 0.5f;
  const float qx = std::fabs(cx - (x + w * 0.5f)) - (w * 0.5f - r);
  const float qy = std::fabs(cy - (y + h * 0.5f)) - (h * 0.5f - r);
  const float outside = std::hypot(std::fmax(qx, 0.0f), std::fmax(qy, 0.0f));
  const float d = outside + std::fmin(std::fmax(qx, qy), 0.0f) - r;  // signed distance
  return std::clamp(0.5f - d, 0.0f, 1.0f);
}

template <typename Image, typename Plot>
void ForRoundedRect(int x, int y, int w, int h, int r, const Image& dst, Plot plot) {
  r = std::clamp(r, 0, std::min(w, h) / 2);
  const int x0 = std::max(0, x), y0 = std::max(0, y);
  const int x1 = std::min(dst.width, x + w), y1 = std::min(dst.height, y + h);
  for (int row = y0; row < y1; ++row) {
    for (int col = x0; col < x1; ++col) {
      const float cover = RoundedCoverage(col, row, x, y, w, h, r);
      if (cover > 0) plot(col, row, cover);
    }
  }
}

}  // namespace

void BlendOver(const RgbaImage& src, int x, int y, RgbImage* dst) {
  const int x0 = std::max(0, x), y0 = std::max(0, y);
  const int x1 = std::min(dst->width, x + src.width), y1 = std::min(dst->height, y + src.height);
  for (int row = y0; row < y1; ++row) {
    for (int col = x0; col < x1; ++col) {
      const size_t s = src.offset(col - x, row - y);
      const int a = src.bytes[s + 3];
      if (a == 0) continue;
      uint8_t* d = &dst->bytes[dst->offset(col, row)];
      for (int i = 0; i < 3; ++i) d[i] = Mix(d[i], src.bytes[s + i], a);
    }
  }
}

void FillRoundedRect(int x, int y, int w, int h, int r, Rgb c, uint8_t alpha, RgbaImage* dst) {
  ForRoundedRect(x, y, w, h, r, *dst, [&](int col, int row, float cover) {
    Over(&dst->bytes[dst->offset(col, row)], c, static_cast<int>(std::lround(cover * alpha)));
  });
}

void FillRoundedRect(int x, int y, int w, int h, int r, Rgb c, uint8_t alpha, RgbImage* dst) {
  ForRoundedRect(x, y, w, h, r, *dst, [&](int col, int row, float cover) {
    uint8_t* d = &dst->bytes[dst->offset(col, row)];
    const int a = static_cast<int>(std::lround(cover * alpha));
    d[0] = Mix(d[0], c.r, a), d[1] = Mix(d[1], c.g, a), d[2] = Mix(d[2], c.b, a);
  });
}

}  // namespace mimic
