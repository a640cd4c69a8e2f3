#include "sender/track/pyramid.h"

#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "common/base/status.h"

namespace mimic {
namespace {

// Pixels at an inner edge of a part that differ from the whole image's
// pyramid: pyrDown's 5 taps reach 2 pixels beyond the pixel they make, and
// the inexact edge of the level above halves; on a part starting on an
// even pixel that settles at 2 pixels on the near side and 1 on the far
// side (tested against the whole image's pyramid).
constexpr int kInexactEdge = 2;

}  // namespace

void ImagePyramid::Build(const cv::Mat& grey, int num_levels) {
  Build(grey, num_levels, cv::Rect(0, 0, grey.cols, grey.rows));
}

void ImagePyramid::Build(const cv::Mat& grey, int num_levels, const cv::Rect& region,
                         int first_level) {
  MIMIC_CHECK(grey.type() == CV_8UC1 && num_levels >= 1 && first_level >= 0);
  // The level count and sizes are the whole image's, whatever is held.
  sizes_.assign(1, grey.size());
  while (static_cast<int>(sizes_.size()) < num_levels) {
    const cv::Size& prev = sizes_.back();
    if (prev.width < 16 || prev.height < 16) break;
    sizes_.emplace_back((prev.width + 1) / 2, (prev.height + 1) / 2);
  }
  const int n = static_cast<int>(sizes_.size());
  const int align = 1 << (n - 1);
  const int pad = kInexactEdge * align;
  auto down = [&](int v) { return std::max(0, (v - pad) / align * align); };
  auto up = [&](int v, int limit) {
    return std::min(limit, (v + pad + align - 1) / align * align);
  };
  const cv::Rect clipped = region & cv::Rect(0, 0, grey.cols, grey.rows);
  cv::Rect part(0, 0, grey.cols, grey.rows);
  if (!clipped.empty()) {
    const int x0 = down(clipped.x), y0 = down(clipped.y);
    part = cv::Rect(x0, y0, up(clipped.x + clipped.width, grey.cols) - x0,
                    up(clipped.y + clipped.height, grey.rows) - y0);
  }
  const bool left = part.x > 0, top = part.y > 0;
  const bool right = part.x + part.width < grey.cols, bottom = part.y + part.height < grey.rows;
  whole_ = !(left || top || right || bottom) && first_level == 0;

  bytes_.resize(n);
  levels_.resize(n);
  origins_.resize(n);
  // Halving the bytes is cheaper than halving floats; the rounding to whole
  // grey levels is far below the sensor noise.
  bytes_[0] = grey(part);
  for (int i = 1; i < n; ++i) cv::pyrDown(bytes_[i - 1], bytes_[i]);
  for (int i = 0; i < n; ++i) {
    const cv::Mat& b = bytes_[i];
    // Level 0 is the frame itself: every pixel is exact.
    const int e = i == 0 ? 0 : kInexactEdge;
    const int x0 = left ? e : 0, y0 = top ? e : 0;
    const int x1 = right ? b.cols - e : b.cols, y1 = bottom ? b.rows - e : b.rows;
    MIMIC_CHECK(x1 > x0 && y1 > y0);
    origins_[i] = cv::Point((part.x >> i) + x0, (part.y >> i) + y0);
    if (i < first_level) {
      levels_[i].release();
      continue;
    }
    // Centred on mid-grey so the correlation's float sums of squares stay
    // small.
    b(cv::Rect(x0, y0, x1 - x0, y1 - y0)).convertTo(levels_[i], CV_32F, 1.0, -128.0);
  }
}

}  // namespace mimic
