// RgbImage: the plain picture value the renderer hands out (read-back of a
// frame) and the PNG codec consumes. 8-bit sRGB, 3 bytes a pixel, rows top
// to bottom (row 0 is the top of the picture, as in PNG and OpenCV), no row
// padding. Small helpers to fill and to paste one image into another, which
// is all a contact sheet needs.
//
// Thread-safety: a value; copy it to hand it to another thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace mimic {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> bytes;  // width * height * 3, row-major, top row first

  RgbImage() = default;
  RgbImage(int w, int h, Rgb fill = {});

  bool empty() const { return width <= 0 || height <= 0; }
  size_t offset(int x, int y) const {
    return (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) * 3;
  }
  Rgb at(int x, int y) const {
    const size_t o = offset(x, y);
    return {bytes[o], bytes[o + 1], bytes[o + 2]};
  }
  void set(int x, int y, Rgb c) {
    const size_t o = offset(x, y);
    bytes[o] = c.r;
    bytes[o + 1] = c.g;
    bytes[o + 2] = c.b;
  }
};

// The same with a straight (not premultiplied) alpha byte after each pixel:
// overlays drawn over the face (gl_overlay.h) and text cards blended onto
// a picture (BlendOver).
struct RgbaImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> bytes;  // width * height * 4, row-major, top row first

  RgbaImage() = default;
  RgbaImage(int w, int h, Rgb fill = {}, uint8_t alpha = 0);

  bool empty() const { return width <= 0 || height <= 0; }
  size_t offset(int x, int y) const {
    return (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) * 4;
  }
  uint8_t alpha(int x, int y) const { return bytes[offset(x, y) + 3]; }
  Rgb at(int x, int y) const {
    const size_t o = offset(x, y);
    return {bytes[o], bytes[o + 1], bytes[o + 2]};
  }
};

// Copies `src` into `dst` with its top-left corner at (x, y); the parts that
// fall outside `dst` are clipped.
void Paste(const RgbImage& src, int x, int y, RgbImage* dst);

// Fills the rectangle [x, x+w) x [y, y+h) of `dst` (clipped) with `c`.
void FillRect(int x, int y, int w, int h, Rgb c, RgbImage* dst);

// Blends `src` over `dst` with its top-left corner at (x, y), by src's
// alpha (clipped).
void BlendOver(const RgbaImage& src, int x, int y, RgbImage* dst);

// Fills a rectangle with rounded corners (radius r pixels, anti-aliased
// edges) with colour `c` at opacity `alpha` (0..255), blended over what is
// there: the cards and pills of the call's windows.
void FillRoundedRect(int x, int y, int w, int h, int r, Rgb c, uint8_t alpha, RgbaImage* dst);
void FillRoundedRect(int x, int y, int w, int h, int r, Rgb c, uint8_t alpha, RgbImage* dst);

}  // namespace mimic
