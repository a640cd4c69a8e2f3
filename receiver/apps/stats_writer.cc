#include "receiver/apps/stats_writer.h"

#include <utility>

#include "common/base/file.h"
#include "common/base/log.h"

namespace mimic {

StatsWriter::StatsWriter(std::string path) : path_(std::move(path)), thread_([this] { Run(); }) {}

StatsWriter::~StatsWriter() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_one();
  if (thread_.joinable()) thread_.join();
}

void StatsWriter::Post(std::string text) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    pending_ = std::move(text);
    has_pending_ = true;
  }
  cv_.notify_one();
}

Status StatsWriter::Finish(const std::string& text) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_one();
  if (thread_.joinable()) thread_.join();
  return WriteFileAtomic(path_, text);
}

void StatsWriter::Run() {
  bool warned = false;
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    cv_.wait(lock, [this] { return stop_ || has_pending_; });
    if (!has_pending_) return;
    std::string text = std::move(pending_);
    has_pending_ = false;
    lock.unlock();
    const Status s = WriteFileAtomic(path_, text);
    if (!s.ok() && !warned) {
      MIMIC_LOG_WARN("stats file: %s", s.ToString().c_str());
      warned = true;
    }
    lock.lock();
  }
}

}  // namespace mimic
