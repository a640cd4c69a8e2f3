// mimic-track: runs face localisation, the per-region correlation networks
// and (by default) view clustering over a video, camera or image sequence;
// prints how often the face was found and how long analysis took, and
// writes the X(t) plot of every region (paper Figure 2(b)) and optionally
// an annotated video with the tracked region windows drawn
// (sender/viz/annotate.h).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/videoio.hpp>

#include "common/base/file.h"
#include "common/base/flags.h"
#include "common/base/progress.h"
#include "sender/capture/source.h"
#include "sender/track/tracker.h"
#include "sender/viz/annotate.h"
#include "sender/viz/line_chart.h"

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
        writer.write(DrawTrackedFrame(frame.grey, state, *tracker));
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
      MIMIC_RETURN_IF_ERROR(WritePng(plot, DrawScoreCharts(states, *tracker, info.description)));
      std::printf("wrote %s\n", plot.c_str());
    }
    return kExitOk;
  });
}
