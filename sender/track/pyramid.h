// ImagePyramid: the frame at full resolution and successive halvings
// (cv::pyrDown: 5x5 Gaussian, keep even pixels), as float grey levels, built
// once per frame and shared by every region's correlation network.
//
// Values are grey level - 128 (correlation does not care about offsets,
// float sums do).
//
// Coordinates: pixel i of level L sits at 2^L * i on level 0 (pyrDown's
// sampling), so a level-0 position p is p / 2^L on level L.
//
// Thread-safety: a value; Build() mutates.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

namespace mimic {

class ImagePyramid {
 public:
  // `grey` is CV_8UC1; builds levels 0..num_levels-1 (fewer if the image
  // gets smaller than 8 pixels on a side).
  void Build(const cv::Mat& grey, int num_levels);

  int num_levels() const { return static_cast<int>(levels_.size()); }
  const cv::Mat& level(int i) const { return levels_[i]; }  // CV_32FC1

 private:
  std::vector<cv::Mat> levels_;
  std::vector<cv::Mat> bytes_;  // CV_8U scratch, reused across frames
};

}  // namespace mimic
