// RenderQuality: when the renderer falls behind its frame clock, steps its
// quality down — multisampling first, then resolution — and back up when
// there is headroom, so the far face keeps its pace on a busy machine. The
// policy alone: it is fed each render's wall time and the render clock's
// period and answers with the level to use; the sink applies it.
//
// Levels, best first: the configured samples halved down to 1 at full
// resolution, then 1 sample at 3/4, 1/2 and 3/8 of the size in each axis
// (a 640x480 face at 1/2 draws a quarter of the pixels).
//
//   behind:   the median render of the last kWindow (15) renders takes more
//             than 75 % of the period → one level down
//   headroom: the median, scaled by what the better level costs more
//             (samples × pixels, an upper bound: vertex work does not grow),
//             stays under 55 % of the period → one level up. Predicting the
//             better level's cost keeps it from stepping up into a level it
//             just fell out of.
// After a change the window restarts and nothing changes for 1 s (15
// renders at least), so one slow frame or the change's own cost cannot
// make it oscillate. A step up that falls back within kProbeUs (3 s) was a
// failed try: the wait before the next step up after that fall doubles,
// up to kMaxUpHoldUs (16 s), and returns to kHoldUs once a step up holds
// for kProbeUs. On a machine whose other jobs take the CPU and give it
// back every few seconds, render times swing between "fits" and "behind"
// whatever the level; without the growing wait the face changed size every
// second or two (15–18 changes in a 28 s loaded call). Why 75 % and not 100 %: the render loop also
// steps the physics and waits for packets; a render that eats the whole period has already fallen
// behind.
//
// Units: microseconds. Thread-safety: not thread-safe; the render loop's.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/base/clock.h"

namespace mimic {

struct RenderLevel {
  int samples = 1;
  double scale = 1.0;  // of the configured width and height
  bool operator==(const RenderLevel& o) const { return samples == o.samples && scale == o.scale; }
};

// "4x MSAA, full size", "1 sample, 1/2 size".
std::string DescribeRenderLevel(const RenderLevel& level);

class RenderQuality {
 public:
  static constexpr int kWindow = 15;
  static constexpr double kBehind = 0.75;
  static constexpr double kHeadroom = 0.55;
  static constexpr Micros kHoldUs = 1'000'000;
  static constexpr Micros kProbeUs = 3'000'000;
  static constexpr Micros kMaxUpHoldUs = 16'000'000;

  // Starts at the best level for `samples` (>= 1).
  explicit RenderQuality(int samples);

  // One render of `render_us` wall time finished at `now`, with the render
  // clock's period `period_us`. True when level() changed.
  bool Observe(Micros render_us, Micros period_us, Micros now);

  const RenderLevel& level() const { return levels_[index_]; }
  int index() const { return index_; }
  const std::vector<RenderLevel>& levels() const { return levels_; }
  int64_t steps_down() const { return steps_down_; }
  // The median render time behind the last change (0 before any).
  Micros median_us() const { return median_us_; }
  int64_t steps_up() const { return steps_up_; }
  // How long after a step down the next step up must wait.
  Micros up_hold_us() const { return up_hold_us_; }

 private:
  std::vector<RenderLevel> levels_;
  int index_ = 0;
  std::vector<Micros> window_;
  Micros hold_until_ = 0;
  Micros up_hold_us_ = kHoldUs;
  Micros up_allowed_at_ = 0;  // no step up before this
  Micros last_up_at_ = -1;    // the step up on trial (-1: none)
  int64_t steps_down_ = 0, steps_up_ = 0;
  Micros median_us_ = 0;
};

}  // namespace mimic
