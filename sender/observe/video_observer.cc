#include "sender/observe/video_observer.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "common/base/file.h"
#include "common/base/progress.h"
#include "sender/capture/source.h"
#include "sender/observe/observation.h"
#include "sender/observe/upright_detector.h"

namespace mimic {
namespace {

void AppendNumber(std::string* out, double v, const char* format) {
  out->push_back(',');
  if (!std::isfinite(v)) return;
  char buf[32];
  std::snprintf(buf, sizeof buf, format, v);
  out->append(buf);
}

}  // namespace

std::string ObserverCsvHeader() {
  std::string h = "frame,time_s,found,mouth_open,mouth_width,ear_l,ear_r,brow_l,brow_r,roll,yaw,pitch";
  for (int i = 0; i < kNumLandmarks; ++i) {
    const std::string n = std::to_string(i);
    h.append(",x").append(n).append(",y").append(n);
  }
  return h;
}

std::string ObserverCsvRow(int64_t frame, double time_s, const std::optional<Landmarks>& face) {
  std::string row = std::to_string(frame);
  AppendNumber(&row, time_s, "%.6f");
  row += face ? ",1" : ",0";
  if (!face) {
    row.append(9 + 2 * kNumLandmarks, ',');
    return row;
  }
  const ObserverSignals s = Measure(*face);
  for (float v : {s.mouth_open, s.mouth_width, s.ear_l, s.ear_r, s.brow_l, s.brow_r, s.roll, s.yaw,
                  s.pitch}) {
    AppendNumber(&row, v, "%.5f");
  }
  for (const Eigen::Vector2f& p : face->p) {
    AppendNumber(&row, p.x(), "%.1f");
    AppendNumber(&row, p.y(), "%.1f");
  }
  return row;
}

StatusOr<VideoObserverSummary> ObserveVideo(const VideoObserverOptions& o) {
  if (o.input.empty()) return InvalidArgument("no input given");
  if (o.csv.empty()) return InvalidArgument("no CSV output given");
  if (o.every < 1) return InvalidArgument("every must be >= 1");
  if (o.max_frames < 0) return InvalidArgument("max_frames must be >= 0");
  const auto t0 = std::chrono::steady_clock::now();
  MIMIC_ASSIGN_OR_RETURN(auto plain, LandmarkDetector::Create(o.detector));
  std::unique_ptr<LandmarkDetector> detector;
  std::unique_ptr<UprightDetector> upright;
  if (o.upright) {
    upright = std::make_unique<UprightDetector>(std::move(plain));
  } else {
    detector = std::move(plain);
  }
  MIMIC_ASSIGN_OR_RETURN(auto source, OpenSource(o.input));
  VideoObserverSummary summary;
  summary.fps = source->info().fps;
  int64_t total = source->info().frame_count;
  if (o.max_frames > 0 && (total <= 0 || total > o.max_frames)) total = o.max_frames;
  std::unique_ptr<ProgressBar> progress;
  if (o.progress) progress = std::make_unique<ProgressBar>("observe", total > 0 ? total : 1);

  std::string text = ObserverCsvHeader() + "\n";
  while (!source->AtEnd() && (o.max_frames == 0 || summary.frames < o.max_frames)) {
    MIMIC_ASSIGN_OR_RETURN(Frame frame, source->Next());
    std::optional<Landmarks> face;
    if (frame.index % o.every == 0) {
      if (upright) {
        // Untracked frames are read alone: their turn too.
        if (!o.detector.track) upright->Reset();
        face = upright->Detect(frame.grey);
      } else {
        face = detector->Detect(frame.grey);
      }
      ++summary.observed;
      if (face) ++summary.found;
    }
    text += ObserverCsvRow(frame.index, frame.capture_time / 1e6, face);
    text += '\n';
    ++summary.frames;
    if (progress) progress->Update(summary.frames);
  }
  if (progress) progress->Done();
  if (summary.frames == 0) return Corrupt(source->info().description + ": no frames");
  MIMIC_RETURN_IF_ERROR(WriteFileAtomic(o.csv, text));
  summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

}  // namespace mimic
