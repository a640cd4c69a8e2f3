#include "receiver/playout/jitter_buffer.h"

#include <algorithm>

#include "common/base/status.h"

namespace mimic {

JitterBuffer::JitterBuffer(JitterBufferConfig config)
    : config_(config), delay_us_(config.initial_delay_us) {
  MIMIC_CHECK(config_.min_delay_us <= config_.initial_delay_us &&
              config_.initial_delay_us <= config_.max_delay_us);
  MIMIC_CHECK(config_.capacity >= 1);
}

void JitterBuffer::Reset() {
  pending_.clear();
  started_ = false;
  gap_pending_ = false;
  history_count_ = 0;
  history_next_ = 0;
  released_count_ = 0;
  released_next_ = 0;
  lost_.fill(Range{});
  lost_next_ = 0;
  base_us_ = 0;
  delay_us_ = config_.initial_delay_us;
  frame_interval_us_ = 0;
}

int64_t JitterBuffer::Unwrap(uint32_t frame) const {
  if (!started_) return frame;
  // The frame number closest to next_frame_ with these low 32 bits.
  const int32_t diff = static_cast<int32_t>(frame - static_cast<uint32_t>(next_frame_));
  return next_frame_ + diff;
}

bool JitterBuffer::RecentlyReleased(int64_t first) const {
  for (size_t i = 0; i < released_count_; ++i) {
    if (released_[i] == first) return true;
  }
  return false;
}

void JitterBuffer::RememberReleased(int64_t first) {
  released_[released_next_] = first;
  released_next_ = (released_next_ + 1) % kHistory;
  released_count_ = std::min(released_count_ + 1, kHistory);
}

uint64_t JitterBuffer::TakeDeclaredLost(int64_t first, int64_t end) {
  uint64_t taken = 0;
  for (Range& r : lost_) {
    const int64_t lo = std::max(r.begin, first);
    const int64_t hi = std::min(r.end, end);
    if (lo >= hi) continue;
    taken += static_cast<uint64_t>(hi - lo);
    // Keep the part before [first, end); a part after it (a bundle inside a
    // longer gap) goes into the slot of the oldest range.
    const Range after{hi, r.end};
    r.end = lo;
    if (after.begin < after.end) {
      lost_[lost_next_] = after;
      lost_next_ = (lost_next_ + 1) % kHistory;
    }
  }
  return taken;
}

void JitterBuffer::UpdateTiming(Micros transit, Micros now) {
  transit_[history_next_] = transit;
  history_next_ = (history_next_ + 1) % kHistory;
  history_count_ = std::min(history_count_ + 1, kHistory);
  base_us_ = *std::min_element(transit_.begin(), transit_.begin() + history_count_);
  std::array<Micros, kHistory> spread{};
  for (size_t i = 0; i < history_count_; ++i) spread[i] = transit_[i] - base_us_;
  const size_t k = (history_count_ * 95) / 100;
  std::nth_element(spread.begin(), spread.begin() + k, spread.begin() + history_count_);
  const Micros target = std::clamp(spread[k] + config_.margin_us, config_.min_delay_us,
                                   config_.max_delay_us);
  if (target > delay_us_) {
    delay_us_ = target;
  } else {
    const Micros dt = std::max<Micros>(0, now - last_update_us_);
    const Micros give_back = static_cast<Micros>(config_.shrink_rate * static_cast<double>(dt));
    delay_us_ = std::max(target, delay_us_ - give_back);
  }
  last_update_us_ = now;
}

bool JitterBuffer::OutsideWindow(uint32_t first_frame, uint32_t frame_count,
                                 uint32_t frame_interval_us) const {
  if (!started_) return false;
  const int64_t interval = std::max<int64_t>(1, frame_interval_us);
  const int64_t window = std::max<int64_t>(1, config_.window_us / interval);
  const int64_t first = Unwrap(first_frame);
  return first > next_frame_ + window || first + frame_count < next_frame_ - window;
}

void JitterBuffer::Push(EncodedBundle bundle, Micros arrival_us, bool decodes_alone) {
  if (bundle.frame_count == 0) return;
  if (OutsideWindow(bundle.first_frame, bundle.frame_count, bundle.frame_interval_us)) {
    const bool ahead = Unwrap(bundle.first_frame) > next_frame_;
    if (!(ahead && decodes_alone)) {
      ++counters_.bundles_out_of_window;
      return;
    }
    // A stream that really moved on (numbers jumped, each side kept its
    // session): start over from this bundle. The frames skipped were never
    // sent in this numbering, so they are not counted lost.
    pending_.clear();
    history_count_ = 0;
    history_next_ = 0;
    delay_us_ = config_.initial_delay_us;
    started_ = false;
    gap_pending_ = true;
  }
  if (!started_) {
    started_ = true;
    next_frame_ = bundle.first_frame;
    last_update_us_ = arrival_us;
  }
  const int64_t first = Unwrap(bundle.first_frame);
  const int64_t end = first + bundle.frame_count;
  const Micros transit = arrival_us - bundle.capture_time_us;
  if (first < next_frame_) {
    if (RecentlyReleased(first)) {
      counters_.frames_duplicate += bundle.frame_count;
    } else {
      // Its frames were already given up as lost: it missed its deadline.
      // They are late, not lost, and a second copy is a duplicate.
      counters_.frames_lost -= TakeDeclaredLost(first, end);
      counters_.frames_late += bundle.frame_count;
      RememberReleased(first);
      // Allow for this much lateness from now on.
      if (has_timing()) {
        const Micros lateness = transit - offset_us();
        if (lateness > 0) {
          delay_us_ = std::min(config_.max_delay_us, delay_us_ + lateness + config_.margin_us);
        }
      }
    }
    return;
  }
  if (pending_.count(first) != 0) {
    counters_.frames_duplicate += bundle.frame_count;
    return;
  }
  UpdateTiming(transit, arrival_us);
  frame_interval_us_ = bundle.frame_interval_us;
  counters_.frames_received += bundle.frame_count;
  pending_.emplace(first, Entry{std::move(bundle), arrival_us});
}

void JitterBuffer::PopReady(Micros now, std::vector<ReleasedBundle>* out) {
  while (!pending_.empty()) {
    auto head = pending_.begin();
    const int64_t first = head->first;
    const EncodedBundle& b = head->second.bundle;
    if (first > next_frame_) {
      // A gap. Its first missing frame was captured (first − next) frame
      // intervals before this bundle's first frame.
      const Micros missing_capture =
          b.capture_time_us - (first - next_frame_) * static_cast<Micros>(b.frame_interval_us);
      const bool deadline_passed = now >= missing_capture + offset_us();
      if (!deadline_passed && pending_.size() <= config_.capacity) break;
      counters_.frames_lost += static_cast<uint64_t>(first - next_frame_);
      lost_[lost_next_] = Range{next_frame_, first};
      lost_next_ = (lost_next_ + 1) % kHistory;
      next_frame_ = first;
      gap_pending_ = true;
    }
    ReleasedBundle r;
    r.after_gap = gap_pending_;
    gap_pending_ = false;
    next_frame_ = first + b.frame_count;
    RememberReleased(first);
    r.bundle = std::move(head->second.bundle);
    pending_.erase(head);
    out->push_back(std::move(r));
  }
}

}  // namespace mimic
