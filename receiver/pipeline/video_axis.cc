#include "receiver/pipeline/video_axis.h"

#include <algorithm>

namespace mimic {

std::optional<Micros> VideoAxis::Place(PlayoutState state, Micros cursor_us, Micros slot_us) {
  const Micros clock_step = std::max<Micros>(0, slot_us - last_slot_);
  last_slot_ = slot_us;
  if (state != PlayoutState::kPlaying) {
    if (last_) *last_ += clock_step;
    return last_;
  }
  if (!last_) {
    last_ = cursor_us;
    return last_;
  }
  const Micros by_clock = *last_ + clock_step;
  Micros place = cursor_us + offset_;
  if (place < *last_ - kMaxBackUs || place > by_clock + kMaxAheadUs) {
    offset_ = by_clock - cursor_us;
    place = by_clock;
  }
  last_ = std::max(*last_, place);
  return last_;
}

}  // namespace mimic
