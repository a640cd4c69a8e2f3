// VideoAxis: where each render goes on the time axis of the receiver's
// video file (--out-video, FixedRateVideo): the sender's capture time the
// render shows, so slot k of the file stands for the input's instant
// start + k·period and the file sits beside the input in sync whatever the
// playout delay did meanwhile. On the render clock instead, a delay that
// shrinks after a slow start (a 1280x720 render under load: 297 ms 1.5 s
// into the call, 45 ms at its end, mimic-recv's status lines) shifted the
// far face against its slots as it shrank.
//
// While the stream plays, a render's place is its cursor plus an offset
// (0 at first), never earlier than the place before: a render that shows
// an earlier instant goes in the same slot. Otherwise (holding, easing,
// ended) the place advances with the render clock from the last one, so a
// freeze fills its slots with the held face. A cursor that jumps back by
// more than kMaxBackUs or ahead by more than kMaxAheadUs past the render
// clock (another session, a sender that restarted its clock) moves the
// offset instead, so the file goes on from where it was. Before the stream
// first plays there is no place: the video has not begun.
//
// Units: microseconds (cursor on the sender's clock, slots on the
// receiver's). Thread-safety: a value; one owner (the render loop).
#pragma once

#include <optional>

#include "common/base/clock.h"
#include "receiver/playout/playout.h"

namespace mimic {

class VideoAxis {
 public:
  static constexpr Micros kMaxBackUs = 500'000;
  static constexpr Micros kMaxAheadUs = 5'000'000;

  // This render's place, or nullopt before the stream first played.
  std::optional<Micros> Place(PlayoutState state, Micros cursor_us, Micros slot_us);

 private:
  std::optional<Micros> last_;
  Micros last_slot_ = 0;
  Micros offset_ = 0;
};

}  // namespace mimic
