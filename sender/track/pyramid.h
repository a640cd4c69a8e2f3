// ImagePyramid: the frame at full resolution and successive halvings
// (cv::pyrDown: 5x5 Gaussian, keep even pixels), as float grey levels, built
// once per frame and shared by every region's correlation network.
//
// Values are grey level - 128 (correlation does not care about offsets,
// float sums do).
//
// Coordinates: pixel i of level L sits at 2^L * i on level 0 (pyrDown's
// sampling), so a level-0 position p is p / 2^L on level L. Positions are
// always the whole image's, whether or not the pyramid holds all of it.
//
// Part of the image: Build() with a region holds only the pixels around
// it, so that a tracked face costs its own size, not the frame's. The part
// is cut from level 0 at a multiple of 2^(levels-1) pixels (then each
// level's part starts on an even pixel, where pyrDown samples), grown by
// the 5-tap filter's reach, and each level keeps only the pixels that
// equal the whole image's pyramid exactly: at every level, the held part
// covers region / 2^L (clipped to the image) and its values are those of
// the whole image's pyramid, bit for bit. Callers that score a position
// outside the held part must not trust it (CorrelationNetwork reports it
// and the tracker searches the whole frame again).
//
// Thread-safety: a value; Build() mutates.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

namespace mimic {

class ImagePyramid {
 public:
  // `grey` is CV_8UC1; builds levels 0..num_levels-1 of the whole image
  // (fewer if the image gets smaller than 8 pixels on a side).
  void Build(const cv::Mat& grey, int num_levels);
  // The same levels, holding only the part of each around `region`
  // (level-0 pixels; the whole image when `region` covers it or misses it),
  // and no float pixels below `first_level` (level(i) empty there: for a
  // caller that scores only coarser levels; the halving still starts at
  // the frame).
  void Build(const cv::Mat& grey, int num_levels, const cv::Rect& region, int first_level = 0);

  int num_levels() const { return static_cast<int>(levels_.size()); }
  // The held part of level i, CV_32FC1 (empty below the first level
  // built); its pixel (0, 0) is pixel origin(i) of the whole image's
  // level i.
  const cv::Mat& level(int i) const { return levels_[i]; }
  cv::Point origin(int i) const { return origins_[i]; }
  // The whole image's level i, pixels.
  cv::Size image_size(int i) const { return sizes_[i]; }
  // Whether every level holds its whole image (and has its pixels).
  bool whole() const { return whole_; }

 private:
  std::vector<cv::Mat> levels_;
  std::vector<cv::Mat> bytes_;  // CV_8U scratch, reused across frames
  std::vector<cv::Point> origins_;
  std::vector<cv::Size> sizes_;
  bool whole_ = true;
};

}  // namespace mimic
