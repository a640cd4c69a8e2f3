// View: one stored appearance of a face region (paper §3) — the literal
// image cut from a frame in the region's canonical window (upright, scale 1,
// level-0 pixels) plus point-wise statistics gathered from the frames the
// view went on to match best: the per-pixel mean and variance of the
// patch's normalised grey levels (zero mean, unit variance over the window).
//
// Weighting: where at least min_count frames have been gathered, pixel i
// gets weight w_i = s0^2 / (s0^2 + var_i), so pixels that vary between
// matching frames (noise, a moving lash line) count less; with no
// statistics every pixel weighs 1.
//
// Thread-safety: a value; not thread-safe to mutate.
#pragma once

#include <opencv2/core.hpp>

namespace mimic {

class View {
 public:
  // `canonical` is CV_32FC1 (any offset; correlation ignores it).
  explicit View(cv::Mat canonical);
  // A stored view: `canonical` as above; `variance` empty or CV_32FC1 of
  // the same size (per-pixel variance of the normalised patches).
  static View FromStored(cv::Mat canonical, cv::Mat variance);

  const cv::Mat& image() const { return image_; }
  cv::Size size() const { return image_.size(); }

  // Adds one frame's canonical patch (same size) to the statistics.
  void Accumulate(const cv::Mat& canonical_patch);
  int stats_count() const { return count_; }
  // Per-pixel mean / variance of the normalised patches (empty if count 0).
  cv::Mat Mean() const;
  cv::Mat Variance() const;
  // CV_32FC1 weights as in the header comment.
  cv::Mat Weights(float s0, int min_count) const;

 private:
  cv::Mat image_;
  cv::Mat mean_, m2_;  // Welford accumulators, CV_64F
  cv::Mat stored_variance_;  // from a profile; used while count_ < min_count
  int count_ = 0;
};

}  // namespace mimic
