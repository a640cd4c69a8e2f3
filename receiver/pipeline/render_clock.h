// RenderClock: when the receiver renders and how far the face's physics
// advances each time — the pacing policy alone, with no clock or sleeping
// inside, so tests drive it with plain numbers.
//
// Fixed rate (files, smooth playout): renders on ticks start + k·period. A
// render stands for the latest tick that has come when it starts; ticks
// that passed unrendered are skipped (a fixed-rate video repeats the frame
// before for them) and the physics steps the whole periods that passed, so
// the face keeps real time however slow rendering is — up to kMaxCatchUpS:
// where the physics itself runs slower than real time (an ASan build, a
// slow machine) each render would otherwise spend longer catching up on
// the last one's and the loop would stall; past it the face's motion slows
// instead.
//
// On arrival (latest playout to a window): a render follows each arrival,
// at most four a period (a flood of packets cannot spin the loop); with no
// packets one every two periods keeps concealment and the skin moving. The
// physics steps the time that passed, at most two periods.
//
// Units: microseconds; steps in seconds.
// Thread-safety: not thread-safe; one owner (the render loop).
#pragma once

#include <cstdint>
#include <optional>

#include "common/base/clock.h"

namespace mimic {

class RenderClock {
 public:
  enum class Mode { kFixedRate, kOnArrival };
  static constexpr double kMaxCatchUpS = 0.25;

  struct Tick {
    Micros slot_us = 0;  // the time this render stands for (its tick, or now)
    double step_s = 0;   // how far to advance the physics first
  };

  RenderClock(Mode mode, Micros start_us, double fps);

  // The earliest time the next render may start.
  Micros NotBefore() const;
  // On arrival: wait for data until this time, then render anyway (none
  // before the first render, and none at a fixed rate).
  std::optional<Micros> DataDeadline() const;
  // A render starts at `now` (>= NotBefore()).
  Tick Begin(Micros now);

  Mode mode() const { return mode_; }
  Micros period_us() const { return period_; }
  int64_t renders() const { return renders_; }

 private:
  Mode mode_;
  double fps_;
  Micros period_;
  Micros next_;  // fixed rate: the next tick
  Micros last_slot_ = 0;
  int64_t renders_ = 0;
};

}  // namespace mimic
