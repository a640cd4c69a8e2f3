#include "sender/viz/annotate.h"

#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "sender/viz/line_chart.h"

namespace mimic {
namespace {

void DrawBox(cv::Mat& bgr, const RegionTransform& t, cv::Size window, const cv::Scalar& color) {
  const cv::RotatedRect box(cv::Point2f(t.tx, t.ty),
                            cv::Size2f(window.width * t.scale, window.height * t.scale),
                            t.roll * 180.0f / static_cast<float>(M_PI));
  cv::Point2f corners[4];
  box.points(corners);
  for (int i = 0; i < 4; ++i) {
    cv::line(bgr, corners[i], corners[(i + 1) % 4], color, 1, cv::LINE_AA);
  }
}

}  // namespace

void DrawTrackedRegions(const PerceptualState& state, const Tracker& tracker, cv::Mat* bgr) {
  if (!state.face_found || !tracker.initialized()) return;
  for (int r = 0; r < tracker.num_regions(); ++r) {
    const auto region = static_cast<FaceRegion>(r);
    DrawBox(*bgr, state.StateOf(region).transform, tracker.network(region).config().window,
            PaletteColor(r));
  }
}

cv::Mat DrawTrackedFrame(const cv::Mat& grey, const PerceptualState& state,
                         const Tracker& tracker) {
  cv::Mat bgr;
  cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
  DrawTrackedRegions(state, tracker, &bgr);
  char label[64];
  std::snprintf(label, sizeof label, "%s %.2f", state.face_found ? "face" : "lost",
                state.confidence);
  cv::putText(bgr, label, cv::Point(4, 14), cv::FONT_HERSHEY_SIMPLEX, 0.45,
              state.face_found ? cv::Scalar(0, 200, 0) : cv::Scalar(0, 0, 255), 1, cv::LINE_AA);
  return bgr;
}

cv::Mat DrawScoreCharts(const std::vector<PerceptualState>& states, const Tracker& tracker,
                        const std::string& title) {
  std::vector<cv::Mat> charts;
  for (int r = 0; r < tracker.num_regions(); ++r) {
    const int views = tracker.network(static_cast<FaceRegion>(r)).num_views();
    std::vector<Series> series(views);
    for (int v = 0; v < views; ++v) {
      series[v].name = "view " + std::to_string(v);
      for (const PerceptualState& s : states) {
        series[v].x.push_back(static_cast<double>(s.frame_index));
        const bool has = s.face_found && v < s.x[r].size();
        series[v].y.push_back(has ? s.x[r](v) : std::nan(""));
      }
    }
    ChartOptions chart;
    chart.title = std::string("X(t) ") + FaceRegionName(static_cast<FaceRegion>(r)) + " - " + title;
    chart.x_label = "frame";
    chart.y_label = "correlation";
    chart.y_min = 0.0;
    chart.y_max = 1.0;
    chart.height = 220;
    charts.push_back(DrawLineChart(series, chart));
  }
  return StackVertical(charts);
}

cv::Mat DrawAnnotations(const cv::Mat& grey, const PerceptualState& state, const Tracker& tracker,
                        const MotorVector& y) {
  cv::Mat bgr;
  cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  DrawTrackedRegions(state, tracker, &bgr);
  // Score bars: one row per region, one bar per view, in the corner.
  const int bar_w = 6, bar_h = 22, x0 = 4;
  int y0 = 4;
  for (int r = 0; r < tracker.num_regions(); ++r) {
    const Eigen::VectorXf& x = state.x[r];
    const cv::Scalar color = PaletteColor(r);
    for (int i = 0; i < x.size() && i < 16; ++i) {
      const float s = std::fmax(0.0f, std::fmin(1.0f, x(i)));
      const int h = static_cast<int>(std::lround(s * bar_h));
      const cv::Rect outline(x0 + i * (bar_w + 1), y0, bar_w, bar_h);
      cv::rectangle(bgr, outline, cv::Scalar(60, 60, 60), cv::FILLED);
      cv::rectangle(bgr, cv::Rect(outline.x, y0 + bar_h - h, bar_w, h), color, cv::FILLED);
      if (i == state.regions[r].best_view)
        cv::rectangle(bgr, outline, cv::Scalar(255, 255, 255), 1);
    }
    y0 += bar_h + 3;
  }
  char line[128];
  std::snprintf(line, sizeof(line), "%s  conf %.2f  jaw %.2f  smile %.2f  blink %.2f/%.2f",
                state.face_found ? "face" : "FACE LOST", state.confidence, y[kJawOpen],
                0.5f * (y[kZygomaticMajorL] + y[kZygomaticMajorR]), y[kUpperEyelidL],
                y[kUpperEyelidR]);
  cv::putText(bgr, line, {4, bgr.rows - 6}, font, 0.38, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(bgr, line, {4, bgr.rows - 6}, font, 0.38, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  return bgr;
}

}  // namespace mimic
