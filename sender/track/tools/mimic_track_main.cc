// mimic-track: runs face localisation, the per-region correlation networks
// and (by default) view clustering over a video, camera or image sequence;
// prints how often the face was found and how long analysis took, and
// writes the X(t) plot of every region (paper Figure 2(b)) and optionally
// an annotated video with the tracked region windows drawn.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "common/base/file.h"
#include "common/base/flags.h"
#include "common/base/progress.h"
#include "sender/capture/source.h"
#include "sender/track/tracker.h"
#include "sender/viz/line_chart.h"

namespace mimic {
namespace {

void DrawRegion(cv::Mat& bgr, const RegionTransform& t, cv::Size window, const cv::Scalar& color) {
  const cv::RotatedRect box(cv::Point2f(t.tx, t.ty),
                            cv::Size2f(window.width * t.scale, window.height * t.scale),
                            t.roll * 180.0f / static_cast<float>(M_PI));
  cv::Point2f corners[4];
  box.points(corners);
  for (int i = 0; i < 4; ++i)
    cv::line(bgr, corners[i], corners[(i + 1) % 4], color, 1, cv::LINE_AA);
}

}  // namespace
}  // namespace mimic

int main(int argc, char** argv) {
  std::string input, plot, video_out, roi_text, cascade_dir = "/usr/share/opencv4/haarcascades";
  double theta = 0.7, fps = 30.0, lost_threshold = 0.45;
  int64_t max_frames = 0, max_views = 12, visible_every = 1;
  bool learn = true, parts = true, count_visible = false;
  mimic::Flags flags("mimic-track", "--input SPEC [--plot X.png] [--video OUT.avi] [options]",
                     "Tracks the face in a video, camera or image sequence with the view-based\n"
                     "correlation networks (full face, eyes, brows, mouth), clustering new views\n"
                     "as expressions change (paper section 3), and prints the fraction of frames\n"
                     "with the face found and the analysis time per frame. --plot writes X(t)\n"
                     "per region (paper Figure 2(b)); --video writes the frames with the tracked\n"
                     "windows drawn.");
  flags.AddString("input", &input,
                  "camera:N, /dev/videoN, a video file, or a folder/glob of images", "SPEC");
  flags.AddString("plot", &plot, "write the X(t) plot of every region to this PNG", "FILE");
  flags.AddString("video", &video_out, "write an annotated video (MJPG .avi)", "FILE");
  flags.AddString("roi", &roi_text, "initial face window instead of the face cascade", "X,Y,W,H");
  flags.AddString("cascade-dir", &cascade_dir, "folder of OpenCV Haar cascades", "DIR");
  flags.AddDouble("theta", &theta, "view clustering threshold (paper: 0.7)");
  flags.AddDouble("lost-threshold", &lost_threshold,
                  "face score below which the face counts as lost");
  flags.AddDouble("fps", &fps, "frame rate of an image sequence", "HZ");
  flags.AddInt("max-frames", &max_frames, "stop after this many frames (0 = all)");
  flags.AddInt("max-views", &max_views, "most views clustering may create per region");
  flags.AddBool("learn", &learn, "cluster new views while tracking (--no-learn: keep the first)");
  flags.AddBool("parts", &parts, "track eyes, brows and mouth as well as the full face");
  flags.AddBool("count-visible", &count_visible,
                "also run the face cascade on every frame and report the found rate among the\n"
                "frames where the cascade sees a face (a reference for 'visible')");
  flags.AddInt("visible-every", &visible_every,
               "with --count-visible, run the cascade on every N-th frame only");
  return mimic::RunMain(flags, argc, argv, [&]() -> mimic::StatusOr<int> {
    using namespace mimic;
    if (input.empty()) return InvalidArgument("--input is required");
    TrackerOptions options;
    options.cascade_dir = cascade_dir;
    options.learn = learn;
    options.theta = static_cast<float>(theta);
    options.lost_threshold = static_cast<float>(lost_threshold);
    options.max_views = static_cast<int>(max_views);
    options.parts = parts;
    if (!roi_text.empty()) {
      MIMIC_ASSIGN_OR_RETURN(cv::Rect roi, ParseRoi(roi_text));
      options.roi = roi;
    }
    MIMIC_ASSIGN_OR_RETURN(auto tracker, Tracker::Create(options));
    MIMIC_ASSIGN_OR_RETURN(FaceLocator reference, FaceLocator::Create(cascade_dir));
    int64_t visible = 0, found_when_visible = 0;
    MIMIC_ASSIGN_OR_RETURN(auto source, OpenSource(input, fps));
    const SourceInfo& info = source->info();
    const int64_t total = max_frames > 0 ? max_frames : info.frame_count;

    cv::VideoWriter writer;
    std::string video_tmp;
    std::vector<PerceptualState> states;
    std::vector<double> analyze_ms;
    ProgressBar progress("track", total > 0 ? total : 1);
    int64_t n = 0, found = 0;
    while (!source->AtEnd() && (max_frames == 0 || n < max_frames)) {
      MIMIC_ASSIGN_OR_RETURN(Frame frame, source->Next());
      const auto t0 = std::chrono::steady_clock::now();
      MIMIC_ASSIGN_OR_RETURN(PerceptualState state, tracker->Process(frame));
      const auto t1 = std::chrono::steady_clock::now();
      analyze_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      if (state.face_found) ++found;
      if (count_visible && frame.index % std::max<int64_t>(1, visible_every) == 0 &&
          reference.Locate(frame.grey)) {
        ++visible;
        if (state.face_found) ++found_when_visible;
      }
      if (!video_out.empty()) {
        if (!writer.isOpened()) {
          video_tmp = video_out + ".part.avi";
          const double rate = info.fps > 0 ? info.fps : fps;
          if (!writer.open(video_tmp, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), rate,
                           frame.grey.size(), true)) {
            return IoError("cannot write video " + video_out);
          }
        }
        cv::Mat bgr;
        cv::cvtColor(frame.grey, bgr, cv::COLOR_GRAY2BGR);
        if (state.face_found) {
          for (int r = 0; r < tracker->num_regions(); ++r) {
            DrawRegion(bgr, state.regions[r].transform,
                       tracker->network(static_cast<FaceRegion>(r)).config().window,
                       PaletteColor(r));
          }
        }
        char label[64];
        std::snprintf(label, sizeof label, "%s %.2f", state.face_found ? "face" : "lost",
                      state.confidence);
        cv::putText(bgr, label, cv::Point(4, 14), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                    state.face_found ? cv::Scalar(0, 200, 0) : cv::Scalar(0, 0, 255), 1,
                    cv::LINE_AA);
        writer.write(bgr);
      }
      states.push_back(std::move(state));
      progress.Update(++n);
    }
    progress.Done();
    if (writer.isOpened()) {
      writer.release();
      std::error_code ec;
      std::filesystem::rename(video_tmp, video_out, ec);
      if (ec) return IoError("cannot move " + video_tmp + " to " + video_out + ": " + ec.message());
    }
    if (n == 0) return Corrupt(info.description + ": no frames");

    std::vector<double> sorted = analyze_ms;
    std::sort(sorted.begin(), sorted.end());
    const double median = sorted[sorted.size() / 2];
    std::printf(
        "%s: %lld frames, face found in %lld (%.1f %%), %lld localisations, "
        "median analysis %.3f ms/frame\n",
        info.description.c_str(), static_cast<long long>(n), static_cast<long long>(found),
        100.0 * found / n, static_cast<long long>(tracker->relocalisations()), median);
    if (count_visible) {
      std::printf(
          "face cascade sees a face in %lld frames; tracker found it in %lld of them "
          "(%.1f %%)\n",
          static_cast<long long>(visible), static_cast<long long>(found_when_visible),
          visible > 0 ? 100.0 * found_when_visible / visible : 0.0);
    }
    if (tracker->initialized()) {
      std::printf("views:");
      for (int r = 0; r < tracker->num_regions(); ++r) {
        std::printf(" %s %d", FaceRegionName(static_cast<FaceRegion>(r)),
                    tracker->network(static_cast<FaceRegion>(r)).num_views());
      }
      std::printf("\n");
    }

    if (!plot.empty()) {
      if (!tracker->initialized()) return NotFound("no face found: nothing to plot");
      std::vector<cv::Mat> charts;
      for (int r = 0; r < tracker->num_regions(); ++r) {
        const int views = tracker->network(static_cast<FaceRegion>(r)).num_views();
        std::vector<Series> series(views);
        for (int v = 0; v < views; ++v) {
          series[v].name = "view " + std::to_string(v);
          for (const PerceptualState& s : states) {
            series[v].x.push_back(static_cast<double>(s.frame_index));
            // A view that did not exist yet, or a frame without the face, has no score.
            const bool has = s.face_found && v < s.x[r].size();
            series[v].y.push_back(has ? s.x[r](v) : std::nan(""));
          }
        }
        ChartOptions chart;
        chart.title = std::string("X(t) ") + FaceRegionName(static_cast<FaceRegion>(r)) + " - " +
                      info.description;
        chart.x_label = "frame";
        chart.y_label = "correlation";
        chart.y_min = 0.0;
        chart.y_max = 1.0;
        chart.height = 220;
        charts.push_back(DrawLineChart(series, chart));
      }
      MIMIC_RETURN_IF_ERROR(WritePng(plot, StackVertical(charts)));
      std::printf("wrote %s\n", plot.c_str());
    }
    return kExitOk;
  });
}
