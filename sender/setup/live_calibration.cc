#include "sender/setup/live_calibration.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>

#include <opencv2/imgproc.hpp>

#include "common/base/clock.h"
#include "common/base/log.h"
#include "common/face/face_model.h"
#include "common/render/face_renderer.h"
#include "common/render/image_window.h"
#include "common/render/png.h"
#include "sender/setup/calibration_screen.h"

namespace mimic {
namespace {

// Captured frames on their way from the capture thread to the main thread:
// a short queue; when it is full (the analysis cannot keep up) the oldest
// frame is dropped and counted, so what is analysed stays recent.
class FrameQueue {
 public:
  // 1 s at 30 fps: the analysis (a few ms a frame) catches up after a slow
  // screen update instead of losing the frames.
  static constexpr int kCapacity = 30;

  void Put(Frame frame) {
    std::lock_guard<std::mutex> lock(mu_);
    if (frames_.size() >= kCapacity) {
      frames_.pop_front();
      ++skipped_;
    }
    frames_.push_back(std::move(frame));
    cv_.notify_one();
  }
  void Finish(Status status) {
    std::lock_guard<std::mutex> lock(mu_);
    finished_ = true;
    status_ = std::move(status);
    cv_.notify_one();
  }
  // The oldest queued frame, waiting up to `wait` for one.
  std::optional<Frame> Take(std::chrono::milliseconds wait) {
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait_for(lock, wait, [&] { return !frames_.empty() || finished_; });
    if (frames_.empty()) return std::nullopt;
    std::optional<Frame> out = std::move(frames_.front());
    frames_.pop_front();
    return out;
  }
  // True once the source has ended or failed and every frame was taken.
  bool Drained(Status* status) {
    std::lock_guard<std::mutex> lock(mu_);
    if (!finished_ || !frames_.empty()) return false;
    *status = status_;
    return true;
  }
  int64_t skipped() {
    std::lock_guard<std::mutex> lock(mu_);
    return skipped_;
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Frame> frames_;
  bool finished_ = false;
  Status status_;
  int64_t skipped_ = 0;
};

// Reads `source` until `stop`, stamping each frame with the time it was
// taken; a file is paced at its own timestamps, like a camera.
void CaptureLoop(Source* source, bool pace, const std::atomic<bool>* stop, FrameQueue* box) {
  const Clock& clock = SteadyClock::Get();
  Micros wall0 = -1, media0 = -1;
  while (!stop->load()) {
    if (source->AtEnd()) {
      box->Finish(EndOfStream());
      return;
    }
    StatusOr<Frame> next = source->Next();
    if (!next.ok()) {
      box->Finish(next.status());
      return;
    }
    Frame frame = std::move(*next);
    if (pace) {
      if (media0 < 0) {
        media0 = frame.capture_time;
        wall0 = clock.NowMicros();
      }
      const Micros due = wall0 + (frame.capture_time - media0);
      // Sleep in short slices so a stop request is seen promptly.
      for (Micros now = clock.NowMicros(); now < due && !stop->load(); now = clock.NowMicros()) {
        std::this_thread::sleep_for(std::chrono::microseconds(std::min<Micros>(due - now, 20'000)));
      }
    }
    frame.capture_time = clock.NowMicros();
    frame.grey = frame.grey.clone();  // the source may reuse its buffer
    box->Put(std::move(frame));
  }
  box->Finish(Status::Ok());
}

bool IsLiveSource(const Source& s) { return s.info().frame_count < 0; }

// RgbImage and the screen's CV_8UC3 pictures share the RGB byte order.
cv::Mat ToMat(const RgbImage& image) {
  return cv::Mat(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.bytes.data()))
      .clone();
}

RgbImage ToRgb(const cv::Mat& rgb) {
  RgbImage out(rgb.cols, rgb.rows);
  rgb.copyTo(cv::Mat(rgb.rows, rgb.cols, CV_8UC3, out.bytes.data()));
  return out;
}

std::vector<TrackedBox> BoxesOf(const PerceptualState& state, const Tracker& tracker) {
  std::vector<TrackedBox> boxes;
  if (!state.face_found || !tracker.initialized()) return boxes;
  for (int r = 0; r < tracker.num_regions(); ++r) {
    const auto region = static_cast<FaceRegion>(r);
    const RegionTransform& t = state.StateOf(region).transform;
    const cv::Size w = tracker.network(region).config().window;
    boxes.push_back(
        {t.tx, t.ty, w.width * t.scale, w.height * t.scale, t.roll, region == FaceRegion::kFace});
  }
  return boxes;
}

}  // namespace

std::vector<std::string> DefaultLiveTargets() {
  return {"neutral", "smile", "surprise", "frown", "jaw_open", "pucker", "blink"};
}

StatusOr<LiveCalibration> RunLiveCalibration(std::unique_ptr<Source> source,
                                             const LiveCalibrationOptions& o,
                                             const std::atomic<bool>* external_stop) {
  MIMIC_CHECK(source != nullptr);
  MIMIC_ASSIGN_OR_RETURN(ModelDrivenSession session,
                         ModelDrivenSession::Create(o.targets, o.session));
  MIMIC_ASSIGN_OR_RETURN(std::unique_ptr<Calibrator> calibrator, Calibrator::Create(o.calibrator));
  CalibrationScreen screen(o.width, o.height);
  if (!screen.has_truetype()) {
    MIMIC_LOG_WARN("DejaVu Sans not found (Debian fonts-dejavu-core); using OpenCV's line font");
  }
  // The window first: without a display this is the one error to report.
  MIMIC_ASSIGN_OR_RETURN(std::unique_ptr<ImageWindow> window,
                         ImageWindow::Create(o.width, o.height, o.title));
  RenderOptions ro;
  ro.width = screen.target_panel_size().width;
  ro.height = screen.target_panel_size().height;
  ro.mode = DisplayMode::kHeadless;
  MIMIC_ASSIGN_OR_RETURN(std::unique_ptr<FaceRenderer> renderer, FaceRenderer::Create(ro));
  FaceModel face;

  LiveCalibration out;
  out.frames_per_target.assign(o.targets.size(), 0);
  std::vector<std::string> names;
  for (const auto& t : o.targets) names.push_back(t.name);

  // The first picture is drawn before any frame is captured: the first
  // render compiles the shaders (seconds on a software rasteriser), which
  // must not stall the session's first hold.
  {
    face.SetActivations(o.targets[0].y);
    MIMIC_RETURN_IF_ERROR(renderer->Render(face.mesh(), o.targets[0].y));
    MIMIC_ASSIGN_OR_RETURN(RgbImage first, renderer->ReadImage());
    CalibrationScreenState s;
    s.target_face = ToMat(first);
    s.target_names = names;
    s.prompt = TargetPrompt(names[0]);
    MIMIC_RETURN_IF_ERROR(window->Show(ToRgb(screen.Draw(s))));
  }

  const bool pace = o.pace_files && !IsLiveSource(*source);
  std::atomic<bool> stop_capture{false};
  FrameQueue queue;
  Source* src = source.get();
  std::thread capture([&] { CaptureLoop(src, pace, &stop_capture, &queue); });
  auto join_capture = [&] {
    stop_capture = true;
    if (capture.joinable()) capture.join();
  };

  const Clock& clock = SteadyClock::Get();
  const Micros started = clock.NowMicros();
  Micros t0 = -1;  // session clock origin: the first frame with a face
  cv::Mat last_grey;
  int shown_target = -1;
  Micros target_since = 0, last_step = started;
  cv::Mat face_rgb;
  Status failure;
  double analysis_us = 0, screen_us = 0;
  int64_t screen_updates = 0;
  const auto session_time = [&](Micros t) { return t0 < 0 ? -1.0 : (t - t0) * 1e-6; };

  while (true) {
    if (window->ShouldClose()) {
      failure =
          Unavailable("calibration cancelled (Esc, Q or the window closed); no profile written");
      break;
    }
    if (external_stop && external_stop->load()) {
      failure = Unavailable("calibration interrupted (signal); no profile written");
      break;
    }
    // Every queued frame is analysed before the screen is drawn again (the
    // analysis is a few ms; the screen takes longer than a frame period).
    bool got_frame = false;
    for (int i = 0; i < FrameQueue::kCapacity && failure.ok(); ++i) {
      std::optional<Frame> frame = queue.Take(std::chrono::milliseconds(got_frame ? 0 : 10));
      if (!frame) break;
      got_frame = true;
      const double t = session_time(frame->capture_time);
      const int label = t < 0 ? -1 : session.LabelFor(t);
      const Micros t_analyse = clock.NowMicros();
      Status added = calibrator->AddFrame(*frame, label);
      analysis_us += clock.NowMicros() - t_analyse;
      if (!added.ok()) {
        failure = added;
        break;
      }
      if (t0 < 0 && calibrator->last_state().face_found) {
        t0 = frame->capture_time;
        MIMIC_LOG_INFO("face found after %.1f s: the session starts (%zu expressions, %.0f s)",
                       (t0 - started) * 1e-6, o.targets.size(), session.duration_s());
      }
      if (label >= 0 && calibrator->last_state().face_found) ++out.frames_per_target[label];
      last_grey = frame->grey;
    }
    if (!failure.ok()) break;
    if (!got_frame) {
      Status end;
      if (queue.Drained(&end)) {
        failure = end.code() == StatusCode::kNotFound
                      ? Unavailable("the input ended before the calibration finished (" +
                                    std::to_string(session.duration_s()) +
                                    " s of session needed); no profile written")
                      : end;
        break;
      }
    }
    const Micros now = clock.NowMicros();
    if (t0 < 0 && o.find_face_timeout_s > 0 && now - started > o.find_face_timeout_s * 1e6) {
      failure = NotFound("no face found in the first " + std::to_string(o.find_face_timeout_s) +
                         " s; no profile written");
      break;
    }
    const double t = session_time(now);
    const ModelDrivenSession::Step step = session.At(std::max(t, 0.0));
    if (t0 >= 0 && step.phase == ModelDrivenSession::Phase::kDone) break;

    const Micros t_screen = clock.NowMicros();
    const int target = t0 < 0 ? 0 : step.target;
    if (target != shown_target) {
      shown_target = target;
      target_since = now;
      face.SetActivations(o.targets[target].y);
    }
    // The face moves into each new expression through its own dynamics;
    // once it has settled the last picture is reused.
    if (face_rgb.empty() || now - target_since < 1'500'000) {
      face.Step(std::min((now - last_step) * 1e-6, 0.1));
      Status drawn = renderer->Render(face.mesh(), o.targets[target].y);
      StatusOr<RgbImage> image = drawn.ok() ? renderer->ReadImage() : StatusOr<RgbImage>(drawn);
      if (!image.ok()) {
        failure = image.status();
        break;
      }
      face_rgb = ToMat(*image);
    }
    last_step = now;

    CalibrationScreenState s;
    s.stage = t0 < 0 ? CalibrationScreenState::Stage::kFindingFace
                     : CalibrationScreenState::Stage::kSession;
    s.step = step;
    s.countdown_s = o.session.countdown_s;
    s.hold_s = o.session.hold_s;
    s.camera = last_grey;
    s.face_found = calibrator->last_state().face_found;
    s.boxes = BoxesOf(calibrator->last_state(), calibrator->tracker());
    s.target_face = face_rgb;
    s.target_names = names;
    s.target = target;
    s.prompt = TargetPrompt(names[target]);
    s.frames_recorded = out.frames_per_target[target];
    Status shown = window->Show(ToRgb(screen.Draw(s)));
    if (!shown.ok()) {
      failure = shown;
      break;
    }
    screen_us += clock.NowMicros() - t_screen;
    ++screen_updates;
    if (!o.screenshot.empty() && !out.screenshot_written && t >= o.screenshot_at_s) {
      StatusOr<RgbImage> shot = window->ReadBack();
      Status written = shot.ok() ? WritePng(o.screenshot, *shot) : shot.status();
      if (!written.ok()) {
        failure = written;
        break;
      }
      out.screenshot_written = true;
      MIMIC_LOG_INFO("screenshot at %.2f s of the session: %s", t, o.screenshot.c_str());
    }
  }
  out.frames_skipped = queue.skipped();
  join_capture();
  if (!failure.ok()) return failure;
  out.session_s = session.duration_s();
  {
    const double wall_s = (clock.NowMicros() - started) * 1e-6;
    const int64_t seen = calibrator->frames_seen();
    MIMIC_LOG_INFO(
        "live calibration: %lld frames analysed in %.1f s (%.1f a second), %lld "
        "dropped (analysis behind); analysis %.1f ms/frame, screen %.1f ms/update",
        static_cast<long long>(seen), wall_s, seen / std::max(wall_s, 1e-3),
        static_cast<long long>(out.frames_skipped), seen ? analysis_us / 1000.0 / seen : 0.0,
        screen_updates ? screen_us / 1000.0 / screen_updates : 0.0);
  }

  for (size_t i = 0; i < o.targets.size(); ++i) {
    if (out.frames_per_target[i] == 0) {
      return NotFound("no frame with a face was recorded while '" + o.targets[i].name +
                      "' was held; no profile written");
    }
  }

  // Fitting: the screen keeps showing where it is.
  CalibrationScreenState s;
  s.stage = CalibrationScreenState::Stage::kFitting;
  s.camera = last_grey;
  s.target_face = face_rgb;
  s.target_names = names;
  s.target = static_cast<int>(names.size()) - 1;
  Micros last_draw = 0;
  const ProgressFn progress = [&](int64_t done, int64_t total) {
    const Micros now = clock.NowMicros();
    if (now - last_draw < 100'000 && done < total) return;
    last_draw = now;
    s.fit_progress = total > 0 ? static_cast<double>(done) / total : 1.0;
    (void)window->Show(ToRgb(screen.Draw(s)));
  };
  progress(0, 1);
  StatusOr<CalibrationResult> result = calibrator->FinishModelDriven(o.targets, progress);
  // The options were checked before the session: a fit that fails now failed
  // on what the camera saw (exit 1).
  if (!result.ok()) {
    return AsInputFailure(result.status().WithContext("calibration failed; no profile written"));
  }
  out.result = std::move(*result);
  out.frames_seen = calibrator->frames_seen();
  out.frames_lost = calibrator->frames_lost();
  out.frames_kept = static_cast<int64_t>(calibrator->kept().size());
  out.tracker = calibrator->ReleaseTracker();
  out.source = std::move(source);
  return out;
}

}  // namespace mimic
