// TextPainter: text for the call's windows (the far face's status card,
// the preview's labels and status strip), rasterised by FreeType from a
// TrueType font (DejaVu Sans from Debian's fonts-dejavu-core by default)
// and blended into an RgbImage or RgbaImage on the CPU; no GL, so it is
// tested without a display and the result goes to the screen through
// ImageWindow or GlOverlay like any other picture.
//
// Text is UTF-8 (a bad byte draws as U+FFFD); one line, no shaping beyond
// FreeType's kerning. Glyphs are cached per size.
//
// Units: pixels; `baseline` is the y of the text's baseline, `size_px`
// the font's pixel size (the em), colours 8-bit sRGB.
// Thread-safety: not thread-safe (FreeType's library and the cache).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "common/base/status.h"
#include "common/render/image.h"

namespace mimic {

// Debian's fonts-dejavu-core paths.
inline constexpr char kDefaultFont[] = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
inline constexpr char kDefaultBoldFont[] = "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf";

class TextPainter {
 public:
  // kNotFound when the font file is missing, kInvalidArgument when FreeType
  // cannot read it as a font.
  static StatusOr<std::unique_ptr<TextPainter>> Open(const std::string& font_path);
  ~TextPainter();
  TextPainter(const TextPainter&) = delete;
  TextPainter& operator=(const TextPainter&) = delete;

  // The advance width of `text` in pixels.
  int Measure(const std::string& text, int size_px);
  // The font's ascender and descender (positive, below the baseline) at
  // `size_px`.
  int Ascent(int size_px);
  int Descent(int size_px);

  // Draws `text` starting at x on `baseline`; returns the x after it.
  int Draw(const std::string& text, int x, int baseline, int size_px, Rgb colour, RgbImage* dst);
  int Draw(const std::string& text, int x, int baseline, int size_px, Rgb colour, RgbaImage* dst);

  // `text` cut at a character boundary and ended with "…" so that it fits
  // `max_width` pixels (unchanged when it fits).
  std::string Fit(const std::string& text, int size_px, int max_width);

 private:
  struct Glyph {
    int left = 0, top = 0, width = 0, height = 0, advance = 0;
    std::vector<uint8_t> coverage;  // width * height
  };
  struct Face;
  TextPainter() = default;
  const Glyph& Get(uint32_t codepoint, int size_px);
  template <typename Image>
  int DrawInto(const std::string& text, int x, int baseline, int size_px, Rgb colour, Image* dst);

  std::unique_ptr<Face> face_;
  std::map<std::pair<int, uint32_t>, Glyph> cache_;  // (size, codepoint)
};

// Decodes UTF-8; each malformed byte becomes U+FFFD.
std::vector<uint32_t> DecodeUtf8(const std::string& text);

}  // namespace mimic
