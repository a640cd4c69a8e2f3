#include "sender/track/ncc.h"

#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "common/base/status.h"

namespace mimic {

UnitTemplate MakeUnitTemplate(const cv::Mat& image, const cv::Mat& weights) {
  MIMIC_CHECK(image.type() == CV_32FC1 && weights.type() == CV_32FC1);
  MIMIC_CHECK(image.size() == weights.size() && image.cols % 2 == 1 && image.rows % 2 == 1);
  UnitTemplate u;
  u.width = image.cols;
  u.height = image.rows;
  u.cx = (u.width - 1) / 2;
  u.cy = (u.height - 1) / 2;
  double sw = 0.0, swt = 0.0;
  for (int y = 0; y < image.rows; ++y) {
    const float* t = image.ptr<float>(y);
    const float* w = weights.ptr<float>(y);
    for (int x = 0; x < image.cols; ++x) {
      sw += w[x];
      swt += w[x] * t[x];
    }
  }
  if (!(sw > 0.0)) return u;
  const double mean = swt / sw;
  double var = 0.0;
  for (int y = 0; y < image.rows; ++y) {
    const float* t = image.ptr<float>(y);
    const float* w = weights.ptr<float>(y);
    int begin = -1, end = -1;
    for (int x = 0; x < image.cols; ++x) {
      if (w[x] > 0.0f) {
        if (begin < 0) begin = x;
        end = x + 1;
        var += w[x] * (t[x] - mean) * (t[x] - mean);
      }
    }
    u.row_offset.push_back(static_cast<int>(u.a.size()));
    if (begin < 0) {
      u.row_begin.push_back(0);
      u.row_length.push_back(0);
      continue;
    }
    u.row_begin.push_back(begin);
    u.row_length.push_back(end - begin);
    for (int x = begin; x < end; ++x) {
      u.a.push_back(static_cast<float>(w[x] * (t[x] - mean)));
      u.w.push_back(w[x]);
    }
  }
  // A template with (almost) no texture cannot be matched: its score would
  // be noise.
  if (!(var > 1e-6 * sw)) return u;
  const float inv = static_cast<float>(1.0 / std::sqrt(var));
  for (float& v : u.a) v *= inv;
  u.sum_w = static_cast<float>(sw);
  u.valid = true;
  return u;
}

float Score(const UnitTemplate& u, const cv::Mat& level, int x, int y) {
  if (!u.valid || !UnitFits(u, level, x, y)) return -1.0f;
  const float* origin = level.ptr<float>(y - u.cy) + (x - u.cx);
  const size_t stride = level.step1();
  const float* a = u.a.data();
  const float* w = u.w.data();
  float sa = 0.0f, sw = 0.0f, sww = 0.0f;
#if defined(__SSE2__)
  __m128 va = _mm_setzero_ps(), vw = _mm_setzero_ps(), vww = _mm_setzero_ps();
#endif
  for (int r = 0; r < u.height; ++r) {
    const int n = u.row_length[r];
    const float* p = origin + r * stride + u.row_begin[r];
    const float* ar = a + u.row_offset[r];
    const float* wr = w + u.row_offset[r];
    int i = 0;
#if defined(__SSE2__)
    for (; i + 4 <= n; i += 4) {
      const __m128 pv = _mm_loadu_ps(p + i);
      const __m128 wp = _mm_mul_ps(_mm_loadu_ps(wr + i), pv);
      va = _mm_add_ps(va, _mm_mul_ps(_mm_loadu_ps(ar + i), pv));
      vw = _mm_add_ps(vw, wp);
      vww = _mm_add_ps(vww, _mm_mul_ps(wp, pv));
    }
#endif
    for (; i < n; ++i) {
      const float wp = wr[i] * p[i];
      sa += ar[i] * p[i];
      sw += wp;
      sww += wp * p[i];
    }
  }
#if defined(__SSE2__)
  alignas(16) float lanes[12];
  _mm_store_ps(lanes, va);
  _mm_store_ps(lanes + 4, vw);
  _mm_store_ps(lanes + 8, vww);
  sa += (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]);
  sw += (lanes[4] + lanes[5]) + (lanes[6] + lanes[7]);
  sww += (lanes[8] + lanes[9]) + (lanes[10] + lanes[11]);
#endif
  // Float sums of squares of grey levels over ~1000 pixels keep ~6
  // significant digits: enough, since the variance is a large part of sww
  // for any textured patch.
  const float var = sww - sw * sw / u.sum_w;
  if (!(var > 1e-3f * u.sum_w)) return 0.0f;
  return sa / std::sqrt(var);
}

}  // namespace mimic
