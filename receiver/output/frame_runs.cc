#include "receiver/output/frame_runs.h"

#include <utility>

namespace mimic {

FrameRuns::FrameRuns(size_t capacity) : capacity_(capacity > 0 ? capacity : 1) {}

bool FrameRuns::Push(FrameRun run) {
  if (run.times <= 0) return true;
  slots_ += run.times;
  if (!full()) {
    runs_.push_back(std::move(run));
    return true;
  }
  runs_.back().times += run.times;
  ++folded_;
  return false;
}

std::optional<FrameRun> FrameRuns::Pop() {
  if (runs_.empty()) return std::nullopt;
  FrameRun run = std::move(runs_.front());
  runs_.pop_front();
  slots_ -= run.times;
  return run;
}

}  // namespace mimic
