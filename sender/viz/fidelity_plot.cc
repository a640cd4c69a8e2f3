#include "sender/viz/fidelity_plot.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "sender/viz/line_chart.h"

namespace mimic {
namespace {

std::vector<double> Standardised(const std::vector<double>& v) {
  double sum = 0, sq = 0;
  int n = 0;
  for (double x : v) {
    if (!std::isfinite(x)) continue;
    sum += x;
    sq += x * x;
    ++n;
  }
  const double mean = n ? sum / n : 0;
  const double sd = n ? std::sqrt(std::max(sq / n - mean * mean, 0.0)) : 0;
  std::vector<double> out(v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    out[i] = std::isfinite(v[i]) && sd > 0 ? (v[i] - mean) / sd : NAN;
  }
  return out;
}

}  // namespace

cv::Mat DrawFidelityPlot(const std::vector<FidelityTrace>& traces, const std::string& title) {
  std::vector<cv::Mat> panels;
  cv::Mat head(36, 1100, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(head, title, {12, 26}, cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  panels.push_back(head);
  for (const FidelityTrace& t : traces) {
    ChartOptions o;
    o.title = t.name;
    o.x_label = "time (s)";
    o.y_label = "z-score";
    o.width = 1100;
    o.height = 200;
    o.y_min = -3.5;
    o.y_max = 3.5;
    panels.push_back(DrawLineChart({{"Mimic (sent)", t.time_s, Standardised(t.mimic), PaletteColor(0)},
                                    {"observer (input)", t.time_s, Standardised(t.observer),
                                     PaletteColor(1)}},
                                   o));
  }
  return StackVertical(panels);
}

}  // namespace mimic
