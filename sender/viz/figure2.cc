#include "sender/viz/figure2.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "common/face/face_model.h"
#include "common/render/face_renderer.h"
#include "sender/viz/line_chart.h"

namespace mimic {
namespace {

cv::Mat ToBgr(const RgbImage& img) {
  cv::Mat rgb(img.height, img.width, CV_8UC3, const_cast<uint8_t*>(img.bytes.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

cv::Mat Label(cv::Mat image, const std::string& text) {
  cv::putText(image, text, {6, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 3,
              cv::LINE_AA);
  cv::putText(image, text, {6, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1,
              cv::LINE_AA);
  return image;
}

}  // namespace

StatusOr<Figure2> DrawFigure2(const std::vector<FrameCsvRow>& rows, const std::string& video,
                              int panels, int thumb) {
  // Panels where the face moves most: the frames with the largest
  // activation change from the median, spread over the clip.
  std::vector<size_t> picks;
  for (int64_t p = 0; p < panels; ++p) {
    const size_t lo = rows.size() * p / panels, hi = rows.size() * (p + 1) / panels;
    size_t best = lo;
    float best_energy = -1;
    for (size_t i = lo; i < hi; ++i) {
      if (!rows[i].found) continue;
      const float e = rows[i].y.head<kNumMuscles>().squaredNorm();
      if (e > best_energy) best_energy = e, best = i;
    }
    picks.push_back(best);
  }

  cv::VideoCapture cap(video);
  if (!cap.isOpened()) return NotFound(video + ": cannot open video");
  std::vector<cv::Mat> inputs;
  {
    size_t want = 0;
    cv::Mat frame;
    for (int64_t i = 0; want < picks.size() && cap.read(frame); ++i) {
      while (want < picks.size() && rows[picks[want]].frame == i) {
        cv::Mat small;
        cv::resize(frame, small,
                   {frame.cols * static_cast<int>(thumb) / frame.rows, static_cast<int>(thumb)});
        char text[48];
        std::snprintf(text, sizeof(text), "t = %.2f s", rows[picks[want]].t);
        inputs.push_back(Label(small, text));
        ++want;
      }
    }
    if (inputs.size() != picks.size()) return Corrupt(video + ": fewer frames than the CSV");
  }

  RenderOptions ro;
  ro.width = static_cast<int>(thumb * 4 / 3) & ~1;
  ro.height = static_cast<int>(thumb) & ~1;
  MIMIC_ASSIGN_OR_RETURN(auto renderer, FaceRenderer::Create(ro));
  FaceModel face;
  std::vector<cv::Mat> faces;
  for (size_t k : picks) {
    MotorVector y = rows[k].y;
    face.Settle(y);
    // Pose is shown in the charts; the rendered face looks straight on.
    for (int c = kNumMuscles; c < kNumControls; ++c) y[c] = Info(c).neutral;
    MIMIC_RETURN_IF_ERROR(renderer->Render(face.mesh(), y));
    MIMIC_ASSIGN_OR_RETURN(RgbImage img, renderer->ReadImage());
    faces.push_back(ToBgr(img));
  }

  const int width = std::max(900, [&] {
    int w = 0;
    for (const auto& m : inputs) w += m.cols;
    return w;
  }());
  std::vector<cv::Mat> charts;
  for (int r = 0; r < kNumFaceRegions; ++r) {
    size_t views = 0;
    for (const auto& row : rows) views = std::max(views, row.x[r].size());
    if (views == 0) continue;
    std::vector<Series> series(views);
    for (size_t v = 0; v < views; ++v) series[v].name = "view " + std::to_string(v);
    for (const auto& row : rows) {
      for (size_t v = 0; v < views; ++v) {
        series[v].x.push_back(row.t);
        series[v].y.push_back(v < row.x[r].size() && row.found ? row.x[r][v] : NAN);
      }
    }
    charts.push_back(DrawLineChart(
        series, {.title = std::string("(b) X(t), ") + FaceRegionName(static_cast<FaceRegion>(r)),
                 .x_label = "seconds",
                 .y_label = "correlation",
                 .width = width,
                 .height = 170,
                 .y_min = 0.0,
                 .y_max = 1.0}));
  }
  const int shown[] = {kJawOpen,      kZygomaticMajorL, kZygomaticMajorR,
                       kUpperEyelidL, kUpperEyelidR,    kFrontalisInnerL,
                       kCorrugatorL,  kOrbicularisOris, kDepressorAnguliOrisL};
  std::vector<Series> ys;
  for (int c : shown) {
    Series s{std::string(Info(c).name), {}, {}, {}};
    for (const auto& row : rows) {
      s.x.push_back(row.t);
      s.y.push_back(row.y[c]);
    }
    ys.push_back(std::move(s));
  }
  const cv::Mat y_chart = DrawLineChart(ys, {.title = "(c) Y(t), muscle activations",
                                             .x_label = "seconds",
                                             .y_label = "activation",
                                             .width = width,
                                             .height = 260,
                                             .y_min = 0.0,
                                             .y_max = 1.0});
  std::vector<cv::Mat> parts = {StackHorizontal(inputs)};
  for (auto& c : charts) parts.push_back(c);
  parts.push_back(y_chart);
  parts.push_back(StackHorizontal(faces));
  Figure2 out;
  out.image = StackVertical(parts);
  for (size_t k : picks) out.panel_times.push_back(rows[k].t);
  return out;
}

}  // namespace mimic
