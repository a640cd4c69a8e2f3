// FrameRuns: the frames a fixed-rate video still has to write, as runs —
// one image and the number of consecutive slots it fills — so a frame
// repeated for the slots a late render missed is a count, not a copy. At
// most `capacity` runs wait; a run pushed onto a full queue is folded into
// the last one: that run's image fills the new run's slots as well (a
// repeat, as if the render had not happened) and the new image is dropped.
// The slots, and so the video's time axis, are never lost; only renders
// are, and every image still lands in the slot it was rendered for or
// later, never earlier.
//
// The policy alone, with no thread or lock inside (FrameWriterThread holds
// one under its mutex), so tests drive it with plain values.
//
// Thread-safety: not thread-safe; one owner.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>

#include "common/render/image.h"

namespace mimic {

struct FrameRun {
  RgbImage image;
  int64_t times = 0;  // consecutive slots it fills, >= 1
};

class FrameRuns {
 public:
  explicit FrameRuns(size_t capacity);  // at least 1

  // Appends `run`, or folds it into the last run when `capacity` are
  // waiting. Returns false when folded (its image dropped).
  bool Push(FrameRun run);
  // The oldest run, or nothing.
  std::optional<FrameRun> Pop();

  bool empty() const { return runs_.empty(); }
  bool full() const { return runs_.size() >= capacity_; }
  size_t size() const { return runs_.size(); }
  // Slots the waiting runs fill.
  int64_t slots() const { return slots_; }
  // Runs folded so far (renders whose image was dropped).
  int64_t folded() const { return folded_; }

 private:
  size_t capacity_;
  std::deque<FrameRun> runs_;
  int64_t slots_ = 0;
  int64_t folded_ = 0;
};

}  // namespace mimic
