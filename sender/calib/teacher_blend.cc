#include "sender/calib/teacher_blend.h"

#include <algorithm>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

#include "common/base/thread_priority.h"
#include "sender/observe/landmark_detector.h"

namespace mimic {

MotorVector BlendWithTeacher(const MotorVector& views, const TeacherFit& fit, double weight,
                             double max_rms_iod) {
  if (fit.iod_px <= 0 || !(fit.rms_px >= 0)) return views;
  const double rel = fit.rms_px / (fit.iod_px * max_rms_iod);
  const double confidence = std::clamp(2.0 - 2.0 * rel, 0.0, 1.0);
  const float w = static_cast<float>(std::clamp(weight, 0.0, 1.0) * confidence);
  MotorVector y = views;
  for (int i = 0; i < kNumControls; ++i) {
    if (i >= kNumMuscles && i != kHeadRoll && i != kHeadYaw && i != kHeadPitch) continue;
    y[i] = (1 - w) * views[i] + w * fit.y[i];
  }
  return ClampToRange(y);
}

struct TeacherBlend::Worker {
  LandmarkTeacher teacher;
  std::unique_ptr<LandmarkDetector> detector;
  std::mutex mu;
  std::condition_variable wake;
  cv::Mat pending;  // the latest frame not yet fitted
  int64_t pending_frame = 0;
  std::optional<TeacherFit> latest;
  int64_t latest_frame = -1;
  int64_t fitted = 0;
  bool stop = false;
  std::thread thread;

  Worker(LandmarkTeacher t, std::unique_ptr<LandmarkDetector> d)
      : teacher(std::move(t)), detector(std::move(d)) {
    thread = std::thread([this] {
      LowerThisThreadPriority();
      Run();
    });
  }
  ~Worker() {
    {
      std::lock_guard<std::mutex> lock(mu);
      stop = true;
    }
    wake.notify_all();
    thread.join();
  }
  void Run() {
    std::unique_lock<std::mutex> lock(mu);
    for (;;) {
      wake.wait(lock, [&] { return stop || !pending.empty(); });
      if (stop) return;
      cv::Mat grey;
      std::swap(grey, pending);
      const int64_t frame = pending_frame;
      lock.unlock();
      const std::optional<Landmarks> seen = detector->Detect(grey);
      std::optional<TeacherFit> fit;
      if (seen) fit = teacher.Fit(*seen);
      lock.lock();
      if (fit) {
        latest = fit;
        latest_frame = frame;
        ++fitted;
      }
    }
  }
};

TeacherBlend::TeacherBlend(LandmarkTeacher teacher, std::unique_ptr<LandmarkDetector> detector,
                           double weight)
    : weight_(weight),
      max_rms_iod_(teacher.options().max_rms_iod),
      worker_(std::make_unique<Worker>(std::move(teacher), std::move(detector))) {}

TeacherBlend::~TeacherBlend() = default;

StatusOr<std::unique_ptr<TeacherBlend>> TeacherBlend::Create(LandmarkTeacher teacher,
                                                             double weight) {
  if (!(weight >= 0 && weight <= 1)) return InvalidArgument("--teacher-blend must be in [0, 1]");
  MIMIC_ASSIGN_OR_RETURN(std::unique_ptr<LandmarkDetector> detector, LandmarkDetector::Create());
  return std::unique_ptr<TeacherBlend>(
      new TeacherBlend(std::move(teacher), std::move(detector), weight));
}

MotorVector TeacherBlend::Blend(const cv::Mat& grey, const MotorVector& views) {
  std::optional<TeacherFit> fit;
  {
    std::lock_guard<std::mutex> lock(worker_->mu);
    grey.copyTo(worker_->pending);
    worker_->pending_frame = frame_;
    if (worker_->latest && frame_ - worker_->latest_frame <= kMaxFitAge) fit = worker_->latest;
  }
  worker_->wake.notify_one();
  ++frame_;
  return fit ? BlendWithTeacher(views, *fit, weight_, max_rms_iod_) : views;
}

int64_t TeacherBlend::frames_fitted() const {
  std::lock_guard<std::mutex> lock(worker_->mu);
  return worker_->fitted;
}

}  // namespace mimic
