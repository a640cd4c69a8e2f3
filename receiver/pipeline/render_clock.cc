#include "receiver/pipeline/render_clock.h"

#include <algorithm>

namespace mimic {

RenderClock::RenderClock(Mode mode, Micros start_us, double fps)
    : mode_(mode),
      fps_(fps > 0 ? fps : 30.0),
      period_(static_cast<Micros>(1e6 / fps_)),
      next_(start_us),
      last_slot_(start_us) {}

Micros RenderClock::NotBefore() const {
  if (mode_ == Mode::kFixedRate) return next_;
  return renders_ > 0 ? last_slot_ + period_ / 4 : next_;
}

std::optional<Micros> RenderClock::DataDeadline() const {
  if (mode_ == Mode::kFixedRate || renders_ == 0) return std::nullopt;
  return last_slot_ + 2 * period_;
}

RenderClock::Tick RenderClock::Begin(Micros now) {
  Tick t;
  if (mode_ == Mode::kOnArrival) {
    t.slot_us = now;
    t.step_s = renders_ > 0 ? std::clamp((now - last_slot_) / 1e6, 0.0, 2.0 / fps_) : 1.0 / fps_;
  } else {
    // The latest tick that has come: a late render skips the ones before.
    t.slot_us = now > next_ ? next_ + (now - next_) / period_ * period_ : next_;
    // Whole periods, so an on-time render steps exactly 1 / fps.
    const int64_t ticks =
        renders_ > 0 ? std::max<int64_t>(1, (t.slot_us - last_slot_) / period_) : 1;
    t.step_s = std::min(static_cast<double>(ticks) / fps_, kMaxCatchUpS);
    next_ = t.slot_us + period_;
  }
  last_slot_ = t.slot_us;
  ++renders_;
  return t;
}

}  // namespace mimic
