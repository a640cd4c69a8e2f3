#include "common/render/text_painter.h"

#include <unistd.h>

#include <algorithm>

#include <ft2build.h>
#include FT_FREETYPE_H

namespace mimic {

struct TextPainter::Face {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  int size_px = 0;  // the size FT_Set_Pixel_Sizes was last called with
  ~Face() {
    if (face) FT_Done_Face(face);
    if (library) FT_Done_FreeType(library);
  }
};

std::vector<uint32_t> DecodeUtf8(const std::string& text) {
  std::vector<uint32_t> out;
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const size_t n = text.size();
  for (size_t i = 0; i < n;) {
    const unsigned char c = s[i];
    const size_t extra = c < 0x80           ? 0
                         : (c >> 5) == 0x6  ? 1
                         : (c >> 4) == 0xe  ? 2
                         : (c >> 3) == 0x1e ? 3
                                            : 4;
    bool ok = extra < 4 && i + extra < n;
    uint32_t cp = c & (0x7f >> extra);
    for (size_t k = 1; ok && k <= extra; ++k) {
      ok = (s[i + k] & 0xc0) == 0x80;
      cp = (cp << 6) | (s[i + k] & 0x3f);
    }
    out.push_back(ok ? cp : 0xfffd);
    i += ok ? 1 + extra : 1;
  }
  return out;
}

StatusOr<std::unique_ptr<TextPainter>> TextPainter::Open(const std::string& font_path) {
  if (::access(font_path.c_str(), R_OK) != 0) {
    return NotFound("font " + font_path + " not found (Debian: fonts-dejavu-core)");
  }
  std::unique_ptr<TextPainter> p(new TextPainter());
  p->face_ = std::make_unique<Face>();
  if (FT_Init_FreeType(&p->face_->library) != 0) return Internal("FreeType failed to start");
  if (FT_New_Face(p->face_->library, font_path.c_str(), 0, &p->face_->face) != 0) {
    return InvalidArgument("font " + font_path + ": FreeType cannot read it");
  }
  return p;
}

TextPainter::~TextPainter() = default;

const TextPainter::Glyph& TextPainter::Get(uint32_t codepoint, int size_px) {
  const auto key = std::make_pair(size_px, codepoint);
  auto it = cache_.find(key);
  if (it != cache_.end()) return it->second;
  Glyph g;
  FT_Face f = face_->face;
  if (face_->size_px != size_px) {
    FT_Set_Pixel_Sizes(f, 0, static_cast<FT_UInt>(size_px));
    face_->size_px = size_px;
  }
  if (FT_Load_Char(f, codepoint, FT_LOAD_RENDER) == 0 ||
      FT_Load_Char(f, 0xfffd, FT_LOAD_RENDER) == 0) {
    const FT_Bitmap& b = f->glyph->bitmap;
    g.left = f->glyph->bitmap_left;
    g.top = f->glyph->bitmap_top;
    g.width = static_cast<int>(b.width);
    g.height = static_cast<int>(b.rows);
    g.advance = static_cast<int>((f->glyph->advance.x + 32) >> 6);
    g.coverage.resize(static_cast<size_t>(g.width) * g.height);
    for (int y = 0; y < g.height; ++y) {
      std::copy_n(b.buffer + static_cast<ptrdiff_t>(y) * b.pitch, g.width,
                  &g.coverage[static_cast<size_t>(y) * g.width]);
    }
  }
  return cache_.emplace(key, std::move(g)).first->second;
}

int TextPainter::Measure(const std::string& text, int size_px) {
  int w = 0;
  for (uint32_t cp : DecodeUtf8(text)) w += Get(cp, size_px).advance;
  return w;
}

int TextPainter::Ascent(int size_px) {
  Get('H', size_px);  // sets the size
  return static_cast<int>((face_->face->size->metrics.ascender + 63) >> 6);
}

int TextPainter::Descent(int size_px) {
  Get('H', size_px);
  return static_cast<int>((-face_->face->size->metrics.descender + 63) >> 6);
}

namespace {

void Plot(RgbImage* dst, int x, int y, Rgb c, int a) {
  uint8_t* d = &dst->bytes[dst->offset(x, y)];
  d[0] = static_cast<uint8_t>((d[0] * (255 - a) + c.r * a + 127) / 255);
  d[1] = static_cast<uint8_t>((d[1] * (255 - a) + c.g * a + 127) / 255);
  d[2] = static_cast<uint8_t>((d[2] * (255 - a) + c.b * a + 127) / 255);
}

void Plot(RgbaImage* dst, int x, int y, Rgb c, int a) {
  uint8_t* d = &dst->bytes[dst->offset(x, y)];
  const int da = d[3];
  const int out_a = a + da * (255 - a) / 255;
  if (out_a == 0) return;
  const int under = da * (255 - a) / 255;
  d[0] = static_cast<uint8_t>((c.r * a + d[0] * under) / out_a);
  d[1] = static_cast<uint8_t>((c.g * a + d[1] * under) / out_a);
  d[2] = static_cast<uint8_t>((c.b * a + d[2] * under) / out_a);
  d[3] = static_cast<uint8_t>(out_a);
}

}  // namespace

template <typename Image>
int TextPainter::DrawInto(const std::string& text, int x, int baseline, int size_px, Rgb colour,
                          Image* dst) {
  for (uint32_t cp : DecodeUtf8(text)) {
    const Glyph& g = Get(cp, size_px);
    for (int gy = 0; gy < g.height; ++gy) {
      const int y = baseline - g.top + gy;
      if (y < 0 || y >= dst->height) continue;
      for (int gx = 0; gx < g.width; ++gx) {
        const int px = x + g.left + gx;
        const int a = g.coverage[static_cast<size_t>(gy) * g.width + gx];
        if (a == 0 || px < 0 || px >= dst->width) continue;
        Plot(dst, px, y, colour, a);
      }
    }
    x += g.advance;
  }
  return x;
}

int TextPainter::Draw(const std::string& text, int x, int baseline, int size_px, Rgb colour,
                      RgbImage* dst) {
  return DrawInto(text, x, baseline, size_px, colour, dst);
}

int TextPainter::Draw(const std::string& text, int x, int baseline, int size_px, Rgb colour,
                      RgbaImage* dst) {
  return DrawInto(text, x, baseline, size_px, colour, dst);
}

std::string TextPainter::Fit(const std::string& text, int size_px, int max_width) {
  if (Measure(text, size_px) <= max_width) return text;
  const std::string ellipsis = "\xe2\x80\xa6";
  const int budget = max_width - Measure(ellipsis, size_px);
  int w = 0;
  size_t cut = 0;
  for (size_t i = 0; i < text.size();) {
    size_t len = 1;
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0xf0)
      len = 4;
    else if (c >= 0xe0)
      len = 3;
    else if (c >= 0xc0)
      len = 2;
    len = std::min(len, text.size() - i);
    const int adv = Measure(text.substr(i, len), size_px);
    if (w + adv > budget) break;
    w += adv;
    i += len;
    cut = i;
  }
  return text.substr(0, cut) + ellipsis;
}

}  // namespace mimic
