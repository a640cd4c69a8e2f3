#include "sender/viz/line_chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/base/file.h"

namespace mimic {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
const cv::Scalar kInk(40, 40, 40);
const cv::Scalar kGrid(225, 225, 225);

// A tick spacing of 1, 2 or 5 × 10^k giving about `target` intervals.
double NiceStep(double span, int target) {
  if (!(span > 0)) return 1.0;
  const double raw = span / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return mag * (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10);
}

std::string TickText(double v, double step) {
  char buf[32];
  const int decimals = step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step)));
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, std::abs(v) < step * 1e-6 ? 0.0 : v);
  return buf;
}

}  // namespace

cv::Scalar PaletteColor(int i) {
  static const cv::Scalar kPalette[] = {
      {180, 119, 31}, {14, 127, 255}, {44, 160, 44},  {40, 39, 214},   {189, 103, 148},
      {75, 86, 140},  {194, 119, 227}, {127, 127, 127}, {34, 189, 188}, {207, 190, 23}};
  return kPalette[((i % 10) + 10) % 10];
}

cv::Mat DrawLineChart(const std::vector<Series>& series, const ChartOptions& options) {
  cv::Mat img(options.height, options.width, CV_8UC3, cv::Scalar(255, 255, 255));
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0;
  double y0 = x0, y1 = -x0;
  for (const auto& s : series) {
    const size_t n = std::min(s.x.size(), s.y.size());
    for (size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
  }
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (options.y_min) y0 = *options.y_min;
  if (options.y_max) y1 = *options.y_max;
  if (x1 <= x0) x1 = x0 + 1;
  if (y1 <= y0) y1 = y0 + 1;

  const int left = 60, right = options.legend ? 170 : 15;
  const int top = options.title.empty() ? 12 : 30, bottom = 42;
  const cv::Rect plot(left, top, std::max(10, options.width - left - right),
                      std::max(10, options.height - top - bottom));
  auto px = [&](double x) { return plot.x + (x - x0) / (x1 - x0) * plot.width; };
  auto py = [&](double y) { return plot.y + plot.height - (y - y0) / (y1 - y0) * plot.height; };

  const double xs = NiceStep(x1 - x0, 8), ys = NiceStep(y1 - y0, 4);
  for (double v = std::ceil(x0 / xs) * xs; v <= x1 + 1e-9 * xs; v += xs) {
    const int x = static_cast<int>(std::lround(px(v)));
    cv::line(img, {x, plot.y}, {x, plot.y + plot.height}, kGrid, 1);
    const std::string t = TickText(v, xs);
    cv::putText(img, t, {x - 4 * static_cast<int>(t.size()), plot.y + plot.height + 16}, kFont,
                0.4, kInk, 1, cv::LINE_AA);
  }
  for (double v = std::ceil(y0 / ys) * ys; v <= y1 + 1e-9 * ys; v += ys) {
    const int y = static_cast<int>(std::lround(py(v)));
    cv::line(img, {plot.x, y}, {plot.x + plot.width, y}, kGrid, 1);
    const std::string t = TickText(v, ys);
    cv::putText(img, t, {plot.x - 8 - 7 * static_cast<int>(t.size()), y + 4}, kFont, 0.4, kInk,
                1, cv::LINE_AA);
  }
  cv::rectangle(img, plot, kInk, 1);

  for (size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    const cv::Scalar color = s.color ? *s.color : PaletteColor(static_cast<int>(k));
    const size_t n = std::min(s.x.size(), s.y.size());
    std::vector<cv::Point> run;
    auto flush = [&] {
      if (run.size() >= 2) cv::polylines(img, run, false, color, 2, cv::LINE_AA);
      if (run.size() == 1) cv::circle(img, run[0], 2, color, cv::FILLED, cv::LINE_AA);
      run.clear();
    };
    for (size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        flush();
        continue;
      }
      const double yc = std::clamp(s.y[i], y0, y1);
      run.emplace_back(static_cast<int>(std::lround(px(s.x[i]))),
                       static_cast<int>(std::lround(py(yc))));
    }
    flush();
    if (options.legend) {
      const int ly = plot.y + 8 + 16 * static_cast<int>(k);
      if (ly < plot.y + plot.height) {
        const int lx = plot.x + plot.width + 12;
        cv::line(img, {lx, ly}, {lx + 18, ly}, color, 2, cv::LINE_AA);
        cv::putText(img, s.name, {lx + 24, ly + 4}, kFont, 0.4, kInk, 1, cv::LINE_AA);
      }
    }
  }
  if (!options.title.empty()) {
    cv::putText(img, options.title, {plot.x, 20}, kFont, 0.55, kInk, 1, cv::LINE_AA);
  }
  if (!options.x_label.empty()) {
    cv::putText(img, options.x_label, {plot.x + plot.width / 2 - 20, options.height - 8}, kFont,
                0.42, kInk, 1, cv::LINE_AA);
  }
  if (!options.y_label.empty()) {
    cv::putText(img, options.y_label, {4, plot.y - 4 > 10 ? plot.y - 4 : 10}, kFont, 0.38, kInk,
                1, cv::LINE_AA);
  }
  return img;
}

namespace {

cv::Mat AsBgr(const cv::Mat& m) {
  if (m.type() == CV_8UC3) return m;
  cv::Mat out;
  if (m.type() == CV_8UC1) {
    cv::cvtColor(m, out, cv::COLOR_GRAY2BGR);
  } else if (m.type() == CV_8UC4) {
    cv::cvtColor(m, out, cv::COLOR_BGRA2BGR);
  } else {
    cv::Mat eight;
    m.convertTo(eight, CV_8U);
    return AsBgr(eight);
  }
  return out;
}

}  // namespace

cv::Mat StackVertical(const std::vector<cv::Mat>& images) {
  int width = 0, height = 0;
  for (const auto& m : images) {
    width = std::max(width, m.cols);
    height += m.rows;
  }
  cv::Mat out(std::max(height, 1), std::max(width, 1), CV_8UC3, cv::Scalar(255, 255, 255));
  int y = 0;
  for (const auto& m : images) {
    if (m.empty()) continue;
    AsBgr(m).copyTo(out(cv::Rect(0, y, m.cols, m.rows)));
    y += m.rows;
  }
  return out;
}

cv::Mat StackHorizontal(const std::vector<cv::Mat>& images) {
  int width = 0, height = 0;
  for (const auto& m : images) {
    height = std::max(height, m.rows);
    width += m.cols;
  }
  cv::Mat out(std::max(height, 1), std::max(width, 1), CV_8UC3, cv::Scalar(255, 255, 255));
  int x = 0;
  for (const auto& m : images) {
    if (m.empty()) continue;
    AsBgr(m).copyTo(out(cv::Rect(x, 0, m.cols, m.rows)));
    x += m.cols;
  }
  return out;
}

Status WritePng(const std::string& path, const cv::Mat& image) {
  if (image.empty()) return InvalidArgument(path + ": refusing to write an empty image");
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", image, bytes)) return Internal(path + ": PNG encoding failed");
  return WriteFileAtomic(path, std::string_view(reinterpret_cast<const char*>(bytes.data()),
                                                bytes.size()));
}

}  // namespace mimic
