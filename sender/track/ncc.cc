#include "sender/track/ncc.h"

#include <algorithm>
#include <atomic>
#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define MIMIC_NCC_AVX2 1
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
  // Spans first, so a and w are allocated once at their final size (grown
  // by push_back they kept up to twice their size in capacity).
  u.row_begin.resize(image.rows);
  u.row_length.resize(image.rows);
  u.row_offset.resize(image.rows);
  int total = 0;
  for (int y = 0; y < image.rows; ++y) {
    const float* w = weights.ptr<float>(y);
    int begin = -1, end = -1;
    for (int x = 0; x < image.cols; ++x) {
      if (w[x] > 0.0f) {
        if (begin < 0) begin = x;
        end = x + 1;
      }
    }
    u.row_offset[y] = total;
    if (begin < 0) {
      u.row_begin[y] = 0;
      u.row_length[y] = 0;
      continue;
    }
    // Zero weights widen the span to whole vector steps where the box has
    // room; they add nothing to any sum.
    const int padded = (end - begin + kNccLanes - 1) / kNccLanes * kNccLanes;
    const int lo = padded <= image.cols ? std::min(begin, image.cols - padded) : begin;
    const int hi = padded <= image.cols ? lo + padded : end;
    u.row_begin[y] = lo;
    u.row_length[y] = hi - lo;
    total += hi - lo;
  }
  u.a.resize(total);
  std::vector<float> packed(total);
  double var = 0.0;
  for (int y = 0; y < image.rows; ++y) {
    const float* t = image.ptr<float>(y);
    const float* w = weights.ptr<float>(y);
    for (int i = 0; i < u.row_length[y]; ++i) {
      const int x = u.row_begin[y] + i, k = u.row_offset[y] + i;
      if (!(w[x] > 0.0f)) continue;  // padding: a and w stay 0
      var += w[x] * (t[x] - mean) * (t[x] - mean);
      u.a[k] = static_cast<float>(w[x] * (t[x] - mean));
      packed[k] = w[x];
    }
  }
  u.w = std::make_shared<const std::vector<float>>(std::move(packed));
  // A template with (almost) no texture cannot be matched: its score would
  // be noise.
  // Set for flat templates too: units sharing weights share it (ScoreShared).
  u.sum_w = static_cast<float>(sw);
  if (!(var > 1e-6 * sw)) return u;
  const float inv = static_cast<float>(1.0 / std::sqrt(var));
  for (float& v : u.a) v *= inv;
  u.valid = true;
  return u;
}

float Score(const UnitTemplate& u, const cv::Mat& level, int x, int y) {
  if (!u.valid || !UnitFits(u, level, x, y)) return -1.0f;
  const float* origin = level.ptr<float>(y - u.cy) + (x - u.cx);
  const size_t stride = level.step1();
  const float* a = u.a.data();
  const float* w = u.w->data();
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

bool SameWeights(const UnitTemplate& a, const UnitTemplate& b) {
  return a.width == b.width && a.height == b.height && a.sum_w == b.sum_w &&
         a.row_begin == b.row_begin && a.row_length == b.row_length &&
         a.row_offset == b.row_offset &&
         (a.w == b.w || (a.w != nullptr && b.w != nullptr && *a.w == *b.w));
}

bool ShareWeights(const UnitTemplate& from, UnitTemplate* u) {
  if (!SameWeights(from, *u)) return false;
  u->w = from.w;
  return true;
}

namespace {

// Up to four views' sum a p over one position, and (kStats) the shared
// sum w p and sum w p^2; `a` holds the views' coefficient arrays.
template <int kViews, bool kStats>
void BlockPortable(const UnitTemplate& g, const float* const* a, const float* origin,
                   size_t stride, float* sa, float* sw, float* sww) {
  float s[kViews] = {}, s_w = 0.0f, s_ww = 0.0f;
  const float* w = g.w->data();
#if defined(__SSE2__)
  __m128 acc[kViews], vw = _mm_setzero_ps(), vww = _mm_setzero_ps();
  for (int k = 0; k < kViews; ++k) acc[k] = _mm_setzero_ps();
#endif
  for (int r = 0; r < g.height; ++r) {
    const int n = g.row_length[r];
    const float* p = origin + r * stride + g.row_begin[r];
    const int off = g.row_offset[r];
    int i = 0;
#if defined(__SSE2__)
    for (; i + 4 <= n; i += 4) {
      const __m128 pv = _mm_loadu_ps(p + i);
      if (kStats) {
        const __m128 wp = _mm_mul_ps(_mm_loadu_ps(w + off + i), pv);
        vw = _mm_add_ps(vw, wp);
        vww = _mm_add_ps(vww, _mm_mul_ps(wp, pv));
      }
      for (int k = 0; k < kViews; ++k) {
        acc[k] = _mm_add_ps(acc[k], _mm_mul_ps(_mm_loadu_ps(a[k] + off + i), pv));
      }
    }
#endif
    for (; i < n; ++i) {
      if (kStats) {
        const float wp = w[off + i] * p[i];
        s_w += wp;
        s_ww += wp * p[i];
      }
      for (int k = 0; k < kViews; ++k) s[k] += a[k][off + i] * p[i];
    }
  }
#if defined(__SSE2__)
  auto sum = [](__m128 v) {
    alignas(16) float l[4];
    _mm_store_ps(l, v);
    return (l[0] + l[1]) + (l[2] + l[3]);
  };
  for (int k = 0; k < kViews; ++k) s[k] += sum(acc[k]);
  if (kStats) {
    s_w += sum(vw);
    s_ww += sum(vww);
  }
#endif
  for (int k = 0; k < kViews; ++k) sa[k] = s[k];
  if (kStats) {
    *sw = s_w;
    *sww = s_ww;
  }
}

#if defined(MIMIC_NCC_AVX2)
__attribute__((target("avx2,fma"))) inline float Sum256(__m256 v) {
  const __m128 q = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  const __m128 h = _mm_add_ps(q, _mm_movehl_ps(q, q));
  return _mm_cvtss_f32(_mm_add_ss(h, _mm_shuffle_ps(h, h, 1)));
}

template <int kViews, bool kStats>
__attribute__((target("avx2,fma"))) void BlockAvx2(const UnitTemplate& g, const float* const* a,
                                                   const float* origin, size_t stride, float* sa,
                                                   float* sw, float* sww) {
  float s[kViews] = {}, s_w = 0.0f, s_ww = 0.0f;
  const float* w = g.w->data();
  __m256 acc[kViews], vw = _mm256_setzero_ps(), vww = _mm256_setzero_ps();
  for (int k = 0; k < kViews; ++k) acc[k] = _mm256_setzero_ps();
  for (int r = 0; r < g.height; ++r) {
    const int n = g.row_length[r];
    const float* p = origin + r * stride + g.row_begin[r];
    const int off = g.row_offset[r];
    int i = 0;
    for (; i + 8 <= n; i += 8) {
      const __m256 pv = _mm256_loadu_ps(p + i);
      if (kStats) {
        const __m256 wp = _mm256_mul_ps(_mm256_loadu_ps(w + off + i), pv);
        vw = _mm256_add_ps(vw, wp);
        vww = _mm256_fmadd_ps(wp, pv, vww);
      }
      for (int k = 0; k < kViews; ++k) {
        acc[k] = _mm256_fmadd_ps(_mm256_loadu_ps(a[k] + off + i), pv, acc[k]);
      }
    }
    for (; i < n; ++i) {
      if (kStats) {
        const float wp = w[off + i] * p[i];
        s_w += wp;
        s_ww += wp * p[i];
      }
      for (int k = 0; k < kViews; ++k) s[k] += a[k][off + i] * p[i];
    }
  }
  for (int k = 0; k < kViews; ++k) s[k] += Sum256(acc[k]);
  if (kStats) {
    s_w += Sum256(vw);
    s_ww += Sum256(vww);
  }
  for (int k = 0; k < kViews; ++k) sa[k] = s[k];
  if (kStats) {
    *sw = s_w;
    *sww = s_ww;
  }
}
#endif

using BlockFn = void (*)(const UnitTemplate&, const float* const*, const float*, size_t, float*,
                         float*, float*);

struct Kernel {
  BlockFn with_stats[4];
  BlockFn views_only[4];
};

constexpr Kernel kPortableKernel = {
    {BlockPortable<1, true>, BlockPortable<2, true>, BlockPortable<3, true>,
     BlockPortable<4, true>},
    {BlockPortable<1, false>, BlockPortable<2, false>, BlockPortable<3, false>,
     BlockPortable<4, false>}};
#if defined(MIMIC_NCC_AVX2)
constexpr Kernel kAvx2Kernel = {
    {BlockAvx2<1, true>, BlockAvx2<2, true>, BlockAvx2<3, true>, BlockAvx2<4, true>},
    {BlockAvx2<1, false>, BlockAvx2<2, false>, BlockAvx2<3, false>, BlockAvx2<4, false>}};
#endif

bool CpuHasAvx2() {
#if defined(MIMIC_NCC_AVX2)
  static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return has;
#else
  return false;
#endif
}

std::atomic<const Kernel*>& ActiveKernel() {
#if defined(MIMIC_NCC_AVX2)
  static std::atomic<const Kernel*> active{CpuHasAvx2() ? &kAvx2Kernel : &kPortableKernel};
#else
  static std::atomic<const Kernel*> active{&kPortableKernel};
#endif
  return active;
}

}  // namespace

NccKernel ActiveNccKernel() {
  return ActiveKernel().load(std::memory_order_relaxed) == &kPortableKernel ? NccKernel::kPortable
                                                                           : NccKernel::kAvx2;
}

bool SetNccKernelForTesting(NccKernel kernel) {
  if (kernel == NccKernel::kPortable) {
    ActiveKernel().store(&kPortableKernel);
    return true;
  }
#if defined(MIMIC_NCC_AVX2)
  if (!CpuHasAvx2()) return false;
  ActiveKernel().store(&kAvx2Kernel);
  return true;
#else
  return false;
#endif
}

void ScoreShared(const UnitTemplate* const* units, int n, const cv::Mat& level, int x, int y,
                 float* out) {
  const UnitTemplate& g = *units[0];
  // Shared weights mean a shared box: one fit test for all.
  if (g.sum_w <= 0.0f || !UnitFits(g, level, x, y)) {
    std::fill(out, out + n, -1.0f);
    return;
  }
  const Kernel& kernel = *ActiveKernel().load(std::memory_order_relaxed);
  const float* origin = level.ptr<float>(y - g.cy) + (x - g.cx);
  const size_t stride = level.step1();
  float sw = 0.0f, sww = 0.0f;
  for (int i = 0; i < n; i += 4) {
    const float* a[4];
    const int m = std::min(4, n - i);
    for (int k = 0; k < m; ++k) a[k] = units[i + k]->a.data();
    const BlockFn fn = i == 0 ? kernel.with_stats[m - 1] : kernel.views_only[m - 1];
    fn(g, a, origin, stride, out + i, &sw, &sww);
  }
  // As in Score().
  const float var = sww - sw * sw / g.sum_w;
  const bool textured = var > 1e-3f * g.sum_w;
  const float inv = textured ? 1.0f / std::sqrt(var) : 0.0f;
  for (int i = 0; i < n; ++i) out[i] = !units[i]->valid ? -1.0f : textured ? out[i] * inv : 0.0f;
}

}  // namespace mimic
