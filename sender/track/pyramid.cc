#include "sender/track/pyramid.h"

#include <opencv2/imgproc.hpp>

#include "common/base/status.h"

namespace mimic {

void ImagePyramid::Build(const cv::Mat& grey, int num_levels) {
  MIMIC_CHECK(grey.type() == CV_8UC1 && num_levels >= 1);
  bytes_.resize(num_levels);
  levels_.resize(num_levels);
  // Halving the bytes is cheaper than halving floats; the rounding to whole
  // grey levels is far below the sensor noise.
  bytes_[0] = grey;
  int n = 1;
  for (; n < num_levels; ++n) {
    const cv::Mat& prev = bytes_[n - 1];
    if (prev.cols < 16 || prev.rows < 16) break;
    cv::pyrDown(prev, bytes_[n]);
  }
  levels_.resize(n);
  // Centred on mid-grey so the correlation's float sums of squares stay small.
  for (int i = 0; i < n; ++i) bytes_[i].convertTo(levels_[i], CV_32F, 1.0, -128.0);
}

}  // namespace mimic
