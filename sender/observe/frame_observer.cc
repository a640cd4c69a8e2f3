#include "sender/observe/frame_observer.h"

#include <condition_variable>
#include <mutex>
#include <thread>
#include <utility>

#include "common/base/thread_priority.h"
#include "sender/observe/landmark_detector.h"

namespace mimic {

struct FrameObserver::Worker {
  std::unique_ptr<LandmarkDetector> detector;
  LandmarkFitter fitter;
  mutable std::mutex mu;
  std::condition_variable wake;  // a frame to observe, or stop
  std::condition_variable done;  // a reading
  cv::Mat pending;
  int64_t pending_index = -1;
  int64_t busy_index = -1;  // being observed
  std::optional<ObservedFrame> latest;
  FrameObserverStats stats;
  bool stop = false;
  std::thread thread;

  Worker(std::unique_ptr<LandmarkDetector> d, LandmarkFitter f, ObserverPriority priority)
      : detector(std::move(d)), fitter(std::move(f)) {
    thread = std::thread([this, priority] {
      if (priority == ObserverPriority::kLowered) LowerThisThreadPriority();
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
      busy_index = pending_index;
      lock.unlock();
      ObservedFrame seen;
      const auto t0 = std::chrono::steady_clock::now();
      seen.landmarks = detector->Detect(grey);
      const auto t1 = std::chrono::steady_clock::now();
      if (seen.landmarks && fitter) seen.fit = fitter(*seen.landmarks);
      const auto t2 = std::chrono::steady_clock::now();
      lock.lock();
      stats.detect_us += std::chrono::duration<double, std::micro>(t1 - t0).count();
      stats.fit_us += std::chrono::duration<double, std::micro>(t2 - t1).count();
      seen.index = busy_index;
      busy_index = -1;
      ++stats.observed;
      if (seen.landmarks) ++stats.found;
      latest = std::move(seen);
      done.notify_all();
    }
  }
};

FrameObserver::FrameObserver(std::unique_ptr<LandmarkDetector> detector, LandmarkFitter fitter,
                             ObserverPriority priority)
    : worker_(std::make_unique<Worker>(std::move(detector), std::move(fitter), priority)) {}

FrameObserver::~FrameObserver() = default;

void FrameObserver::Submit(int64_t index, const cv::Mat& grey) {
  {
    std::lock_guard<std::mutex> lock(worker_->mu);
    if (!worker_->pending.empty()) ++worker_->stats.skipped;
    grey.copyTo(worker_->pending);
    worker_->pending_index = index;
    ++worker_->stats.submitted;
  }
  worker_->wake.notify_one();
}

std::optional<ObservedFrame> FrameObserver::Await(int64_t index,
                                                  std::chrono::microseconds timeout) {
  std::unique_lock<std::mutex> lock(worker_->mu);
  auto ready = [&] { return worker_->latest && worker_->latest->index >= index; };
  // Only wait for a frame that is still coming.
  const bool coming = worker_->busy_index == index || worker_->pending_index == index;
  if (coming) worker_->done.wait_for(lock, timeout, ready);
  if (worker_->latest && worker_->latest->index == index) return worker_->latest;
  return std::nullopt;
}

std::optional<ObservedFrame> FrameObserver::Latest() const {
  std::lock_guard<std::mutex> lock(worker_->mu);
  return worker_->latest;
}

FrameObserverStats FrameObserver::stats() const {
  std::lock_guard<std::mutex> lock(worker_->mu);
  return worker_->stats;
}

}  // namespace mimic
