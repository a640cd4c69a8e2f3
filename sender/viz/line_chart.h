// Line charts and image files for the tools' pictures: X(t) and Y(t) plots
// in the style of the paper's Figure 2, bitrate over time, and contact
// sheets. Draws with OpenCV into a BGR cv::Mat; no GUI.
//
// Units are whatever the caller plots; axes are labelled with nice ticks.
// Thread-safety: functions are reentrant; no shared state.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "common/base/status.h"

namespace mimic {

struct Series {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;  // same length as x; non-finite values break the line
  std::optional<cv::Scalar> color;  // BGR; default from a 10-colour palette
};

struct ChartOptions {
  std::string title;
  std::string x_label;
  std::string y_label;
  int width = 900;
  int height = 300;
  std::optional<double> y_min, y_max;  // default: from the data
  bool legend = true;
};

// The palette colour for series `i` (tab10-like, BGR).
cv::Scalar PaletteColor(int i);

// Draws the series on white with axes, ticks, title and legend.
cv::Mat DrawLineChart(const std::vector<Series>& series, const ChartOptions& options);

// Places images top to bottom (left-aligned, white padding to the widest),
// or left to right (top-aligned).
cv::Mat StackVertical(const std::vector<cv::Mat>& images);
cv::Mat StackHorizontal(const std::vector<cv::Mat>& images);

// Encodes `image` as PNG and writes it atomically.
Status WritePng(const std::string& path, const cv::Mat& image);

}  // namespace mimic
