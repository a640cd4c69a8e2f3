// Clock: the one source of time for stages that need it, so that tests can
// drive time by hand. Times are microseconds on a monotonic axis whose
// origin is arbitrary (steady_clock's); never wall-clock dates.
//
// Thread-safety: SteadyClock is safe from any thread. ManualClock is safe
// from any thread too (its time is an atomic), but only a test advances it.
#pragma once

#include <atomic>
#include <cstdint>

namespace mimic {

using Micros = int64_t;

class Clock {
 public:
  virtual ~Clock() = default;
  virtual Micros NowMicros() const = 0;
};

class SteadyClock final : public Clock {
 public:
  Micros NowMicros() const override;
  // The process-wide instance, for apps.
  static const SteadyClock& Get();
};

class ManualClock final : public Clock {
 public:
  explicit ManualClock(Micros start = 0) : now_(start) {}
  Micros NowMicros() const override { return now_.load(std::memory_order_relaxed); }
  void Advance(Micros delta) { now_.fetch_add(delta, std::memory_order_relaxed); }
  void Set(Micros t) { now_.store(t, std::memory_order_relaxed); }

 private:
  std::atomic<Micros> now_;
};

}  // namespace mimic
