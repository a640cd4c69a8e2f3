// Zero-mean normalized correlation of a unit template with an image patch,
// optionally weighted per pixel (paper §3: "a literal image or template
// (but with some point-wise statistics)"). This is the inner loop of the
// correlation network, written by hand because cv::matchTemplate computes a
// whole score map, while the search needs a few dozen scattered positions.
//
// For template t, weights w (0 outside the unit's rotated window) and
// patch p, with weighted means mu_t, mu_p and W = sum w:
//   M(t, p) = sum w (t - mu_t)(p - mu_p)
//             / sqrt( sum w (t - mu_t)^2 * sum w (p - mu_p)^2 )
// Precomputing a = w (t - mu_t) / sqrt(sum w (t - mu_t)^2) (so sum a = 0)
// leaves three running sums per position:
//   M = sum a p / sqrt( sum w p^2 - (sum w p)^2 / W ).
// M is invariant to p -> g p + o for any gain g > 0 and offset o.
//
// Storage: only the span of non-zero weights of each row is kept, packed,
// so a rotated window costs its area, not its bounding box's; each span is
// widened with zero weights to a multiple of kNccLanes pixels where the box
// allows, so the vector loops need no scalar tail.
//
// Several views at one position (ScoreShared): units built with equal
// weights (SameWeights: the usual case, every view weighted by its window
// and ellipse alone) share sum w p and sum w p^2, so those are summed once
// and only sum a p per view; the patch's pixels are read once for up to
// four views. With AVX2 and FMA (checked at run time, the build assumes
// neither) eight pixels a step. Scores equal Score()'s up to float rounding
// (summation order, fused multiply-adds): |difference| well under 1e-5.
//
// Thread-safety: UnitTemplate is an immutable value once built; Score() and
// ScoreShared() are reentrant.
#pragma once

#include <memory>
#include <vector>

#include <opencv2/core.hpp>

namespace mimic {

// Row spans are widened to multiples of this many pixels (an AVX register).
constexpr int kNccLanes = 8;

struct UnitTemplate {
  int width = 0;  // bounding box, pixels of the unit's pyramid level
  int height = 0;
  int cx = 0;  // the window centre inside the box (integer pixel)
  int cy = 0;
  std::vector<int> row_begin;   // per row: first column with w > 0
  std::vector<int> row_length;  // per row: number of columns kept
  std::vector<int> row_offset;  // per row: index of its first value in a/w
  std::vector<float> a;         // normalised zero-mean weighted template
  // Weights, a.size() of them; null only for a unit with no weight at all.
  std::shared_ptr<const std::vector<float>> w;
  float sum_w = 0.0f;
  bool valid = false;  // false if the template is flat (no texture)

  int pixels() const { return static_cast<int>(a.size()); }
};

// Builds the unit from a template image and weights of the same size
// (CV_32F; weights >= 0, 0 = not part of the window). The centre is the
// box centre ((width-1)/2, (height-1)/2), width and height odd.
UnitTemplate MakeUnitTemplate(const cv::Mat& image, const cv::Mat& weights);

// True if the unit centred at (x, y) lies inside `level`.
inline bool UnitFits(const UnitTemplate& u, const cv::Mat& level, int x, int y) {
  return x - u.cx >= 0 && y - u.cy >= 0 && x - u.cx + u.width <= level.cols &&
         y - u.cy + u.height <= level.rows;
}

// M at centre (x, y) of `level` (CV_32FC1). Returns -1 if the unit does not
// fit or is invalid, 0 for a flat patch (no texture, no correlation).
// The straightforward one-unit loop (SSE2): the reference ScoreShared is
// tested against, and what CorrelationNetwork::SearchUnbatched uses.
float Score(const UnitTemplate& u, const cv::Mat& level, int x, int y);

// True if a and b have the same box, spans and weights, so ScoreShared may
// score them together.
bool SameWeights(const UnitTemplate& a, const UnitTemplate& b);

// Points u's weights at `from`'s copy when they are the same (SameWeights)
// and returns whether it did; scores do not change.
bool ShareWeights(const UnitTemplate& from, UnitTemplate* u);

// out[i] = Score(*units[i], level, x, y) up to float rounding, for n >= 1
// units with SameWeights as units[0] (the caller's promise, unchecked: this
// is the inner loop).
void ScoreShared(const UnitTemplate* const* units, int n, const cv::Mat& level, int x, int y,
                 float* out);
inline float ScoreFast(const UnitTemplate& u, const cv::Mat& level, int x, int y) {
  const UnitTemplate* p = &u;
  float out;
  ScoreShared(&p, 1, level, x, y, &out);
  return out;
}

// Which loop ScoreShared runs: AVX2 with FMA where the CPU has them, else
// SSE2. Tests force the portable one to compare both.
enum class NccKernel { kPortable, kAvx2 };
NccKernel ActiveNccKernel();
// Returns false (changing nothing) when the CPU cannot run `kernel`.
bool SetNccKernelForTesting(NccKernel kernel);

}  // namespace mimic
