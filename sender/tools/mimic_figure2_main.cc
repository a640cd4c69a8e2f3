// mimic-figure2: the paper's Figure 2 for a run of the sender — (a) input
// frames, (b) view scores X(t) per region, (c) muscle activations Y(t),
// (d) the face model rendered with the activations of the same frames —
// from the per-frame CSV that `mimic-send --csv` writes and the input video.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "common/base/flags.h"
#include "common/face/face_model.h"
#include "common/render/face_renderer.h"
#include "sender/track/perceptual_state.h"
#include "sender/viz/line_chart.h"

namespace mimic {
namespace {

struct Row {
  int64_t frame = 0;
  double t = 0;
  bool found = false;
  std::array<std::vector<double>, kNumFaceRegions> x;
  MotorVector y = NeutralMotorVector();
};

StatusOr<std::vector<Row>> ReadCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) return NotFound(path + ": cannot open");
  std::string line;
  if (!std::getline(in, line) || line.rfind("frame,time_s", 0) != 0) {
    return Corrupt(path + ": not a mimic-send --csv file (header missing)");
  }
  std::vector<Row> rows;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    const size_t want = 4 + kNumFaceRegions + kNumControls;
    if (cells.size() != want) {
      return Corrupt(path + ":" + std::to_string(line_no) + ": expected " + std::to_string(want) +
                     " columns, got " + std::to_string(cells.size()));
    }
    Row r;
    try {
      r.frame = std::stoll(cells[0]);
      r.t = std::stod(cells[1]);
      r.found = cells[2] == "1";
      for (int k = 0; k < kNumFaceRegions; ++k) {
        std::stringstream xs(cells[4 + k]);
        std::string v;
        while (std::getline(xs, v, ';')) r.x[k].push_back(std::stod(v));
      }
      for (int c = 0; c < kNumControls; ++c) r.y[c] = std::stof(cells[4 + kNumFaceRegions + c]);
    } catch (const std::exception&) {
      return Corrupt(path + ":" + std::to_string(line_no) + ": malformed number");
    }
    rows.push_back(std::move(r));
  }
  if (rows.empty()) return Corrupt(path + ": no frames");
  return rows;
}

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
}  // namespace mimic

int main(int argc, char** argv) {
  std::string csv, video, out;
  int64_t panels = 5, thumb = 200;
  mimic::Flags flags("mimic-figure2", "--csv FRAMES.csv --video INPUT --out FIGURE.png",
                     "Draws the paper's Figure 2 for a sender run: (a) input frames, (b) view\n"
                     "scores X(t) per region, (c) muscle activations Y(t), (d) the face model\n"
                     "rendered with the same frames' activations. FRAMES.csv comes from\n"
                     "`mimic-send --csv`; INPUT is the video the sender read.");
  flags.AddString("csv", &csv, "per-frame scores and activations from mimic-send --csv", "FILE");
  flags.AddString("video", &video, "the sender's input video", "FILE");
  flags.AddString("out", &out, "PNG to write", "FILE");
  flags.AddInt("panels", &panels, "number of frames shown in rows (a) and (d)");
  flags.AddInt("thumb", &thumb, "height of each frame in pixels");
  return mimic::RunMain(flags, argc, argv, [&]() -> mimic::StatusOr<int> {
    using namespace mimic;
    if (csv.empty() || video.empty() || out.empty()) {
      return InvalidArgument("--csv, --video and --out are required");
    }
    if (panels < 1 || panels > 12) return InvalidArgument("--panels must be 1..12");
    if (thumb < 64 || thumb > 720) return InvalidArgument("--thumb must be 64..720");
    MIMIC_ASSIGN_OR_RETURN(std::vector<Row> rows, ReadCsv(csv));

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
          cv::resize(frame, small, {frame.cols * static_cast<int>(thumb) / frame.rows,
                                    static_cast<int>(thumb)});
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
                   .x_label = "seconds", .y_label = "correlation", .width = width,
                   .height = 170, .y_min = 0.0, .y_max = 1.0}));
    }
    const int shown[] = {kJawOpen, kZygomaticMajorL, kZygomaticMajorR, kUpperEyelidL,
                         kUpperEyelidR, kFrontalisInnerL, kCorrugatorL, kOrbicularisOris,
                         kDepressorAnguliOrisL};
    std::vector<Series> ys;
    for (int c : shown) {
      Series s{std::string(Info(c).name), {}, {}, {}};
      for (const auto& row : rows) {
        s.x.push_back(row.t);
        s.y.push_back(row.y[c]);
      }
      ys.push_back(std::move(s));
    }
    const cv::Mat y_chart =
        DrawLineChart(ys, {.title = "(c) Y(t), muscle activations", .x_label = "seconds",
                           .y_label = "activation", .width = width, .height = 260,
                           .y_min = 0.0, .y_max = 1.0});
    std::vector<cv::Mat> parts = {StackHorizontal(inputs)};
    for (auto& c : charts) parts.push_back(c);
    parts.push_back(y_chart);
    parts.push_back(StackHorizontal(faces));
    cv::Mat figure = StackVertical(parts);
    MIMIC_RETURN_IF_ERROR(WritePng(out, figure));
    std::printf("wrote %s (%dx%d): %zu frames, panels at", out.c_str(), figure.cols, figure.rows,
                rows.size());
    for (size_t k : picks) std::printf(" %.2fs", rows[k].t);
    std::printf("\n");
    return kExitOk;
  });
}
