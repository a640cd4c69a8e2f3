#include "common/transport/channel_loss.h"

#include <algorithm>

namespace mimic {

bool ChannelLossMeter::Seen(int64_t first) const {
  return std::find(seen_.begin(), seen_.begin() + seen_count_, first) !=
         seen_.begin() + seen_count_;
}

void ChannelLossMeter::OnFirstCopy(uint32_t first_frame, uint32_t frame_count) {
  if (frame_count == 0) return;
  // The number nearest the newest end with these low 32 bits.
  const int64_t first = started_
                            ? end_ + static_cast<int32_t>(first_frame - static_cast<uint32_t>(end_))
                            : first_frame;
  const int64_t end = first + frame_count;
  if (!started_ || first - end_ > kMaxJump || end_ - end > kMaxJump) {
    started_ = true;
    seen_count_ = 0;
    frames_ += frame_count;
    end_ = end;
  } else if (Seen(first)) {
    return;
  } else if (first >= end_) {
    lost_ += static_cast<uint64_t>(first - end_);
    frames_ += static_cast<uint64_t>(end - end_);
    end_ = end;
  } else {
    // Reordered: its frames were counted lost when a later packet came.
    lost_ -= std::min<uint64_t>(lost_, frame_count);
  }
  seen_[seen_next_] = first;
  seen_next_ = (seen_next_ + 1) % seen_.size();
  seen_count_ = std::min(seen_count_ + 1, seen_.size());
}

}  // namespace mimic
