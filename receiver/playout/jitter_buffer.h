// JitterBuffer: orders received EncodedBundles by frame number, drops and
// counts duplicates and late arrivals, decides when a missing bundle is
// lost, and estimates the playout offset that maps the sender's capture
// clock onto the receiver's.
//
// Playout time of a frame captured at t (sender clock):
//     play(t) = t + base + delay
// where base = min over the last kHistory bundles of the transit
// d_i = arrival_i − capture_i (clock offset + fastest network path + the
// bundling wait, since a bundle leaves after its last frame), and delay is
// the jitter allowance: the 95th percentile of d_i − base over the same
// history plus a 5 ms margin, bounded to [min_delay, max_delay]. The
// allowance grows at once (to the new percentile, or by the lateness of a
// late bundle) and shrinks by at most shrink_rate (1 %: 10 ms per second),
// so a burst of jitter is absorbed and a calm spell slowly buys latency
// back. Compare RFC 3550 §6.4.1 (interarrival jitter), which averages |ΔD|;
// a percentile of the transit spread is what a playout deadline needs.
//
// play(t) is the deadline for the frame captured at t to be here. A smooth
// playout that interpolates needs the frame after its cursor, so its
// cursor runs one frame interval behind it: cursor = now − offset −
// frame_interval (PlayoutPipeline). Without that interval the cursor
// overtakes the newest frame for part of every interval whenever the
// allowance is below one interval (20 ms vs 41.7 ms at 24 fps), and a
// lossless stream is concealed instead of shown.
//
// Bundles are released strictly in frame order, as soon as the next
// expected frame is at the head; a gap is declared lost (frames counted)
// when the playout time of its first missing frame has passed (the moment
// the smooth cursor reaches the frame before it and would interpolate
// towards it), and the next released bundle is flagged `after_gap` so the
// decoder path can resynchronise at an intra frame.
//
// Each frame is counted once: received (in time), lost (never arrived),
// late (arrived after its gap was given up) or duplicate. A bundle that
// turns up after its frames were declared lost moves them from lost to
// late: it did arrive, after a stall or a reordering longer than the
// allowance. A second copy of it is a duplicate.
//
// Frame numbers come from the network, so a bundle far from the playout
// point is not believed on its number alone: one more than window_us of
// frames ahead of the next frame to release (or that far behind it) is
// dropped and counted (bundles_out_of_window) unless the caller has checked
// that it decodes on its own (Push's `decodes_alone`: an intra bundle that
// a fresh decoder accepts). Only such a bundle makes the buffer jump: what
// it held is dropped and the stream continues from there. Without the
// check, one forged packet 100,000 frames ahead would declare every frame
// before it lost and make the real stream "late" for the rest of the session.
//
// Memory is bounded: at most `capacity` bundles are held (beyond that the
// oldest gap is declared lost at once) and fixed-size histories.
//
// Units: microseconds; frame numbers wrap at 2^32 and are unwrapped
// internally. Thread-safety: none (PlayoutPipeline adds the lock).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <vector>

#include "common/base/clock.h"
#include "common/codec/codec_types.h"
#include "common/transport/counters.h"

namespace mimic {

struct JitterBufferConfig {
  Micros min_delay_us = 20'000;
  Micros max_delay_us = 300'000;
  Micros initial_delay_us = 60'000;
  Micros margin_us = 5'000;
  double shrink_rate = 0.01;  // delay µs given back per µs of wall time
  size_t capacity = 128;      // bundles held at most
  // How far (in frame time) from the next frame to release a bundle's
  // number may lie to be taken on its number alone.
  Micros window_us = 10'000'000;
};

struct ReleasedBundle {
  EncodedBundle bundle;
  bool after_gap = false;  // frames before this one were lost
};

class JitterBuffer {
 public:
  static constexpr size_t kHistory = 64;

  explicit JitterBuffer(JitterBufferConfig config = {});

  // `decodes_alone`: the bundle starts with an intra frame that a fresh
  // decoder accepts; only such a bundle may move the buffer outside its
  // window (see above).
  void Push(EncodedBundle bundle, Micros arrival_us, bool decodes_alone = false);
  // Whether a bundle with this first frame and count lies outside the
  // window, so that Push would need `decodes_alone` to take it.
  bool OutsideWindow(uint32_t first_frame, uint32_t frame_count, uint32_t frame_interval_us) const;
  // Appends, in frame order, every bundle that can be released at `now`.
  void PopReady(Micros now, std::vector<ReleasedBundle>* out);
  // Forget everything but the counters (new session).
  void Reset();

  // play(t) − t: base + delay, valid once has_timing().
  Micros offset_us() const { return base_us_ + delay_us_; }
  Micros delay_us() const { return delay_us_; }
  // The fastest recent transit (capture → arrival, incl. the clock offset).
  Micros base_us() const { return base_us_; }
  // The nominal spacing of the stream's frames (of the newest bundle
  // taken in), 0 before the first.
  Micros frame_interval_us() const { return frame_interval_us_; }
  bool has_timing() const { return history_count_ > 0; }
  size_t size() const { return pending_.size(); }
  const Counters& counters() const { return counters_; }

 private:
  struct Entry {
    EncodedBundle bundle;
    Micros arrival_us;
  };
  int64_t Unwrap(uint32_t frame) const;
  void UpdateTiming(Micros transit, Micros now);
  bool RecentlyReleased(int64_t first) const;
  void RememberReleased(int64_t first);
  // Frames of [first, end) declared lost before; forgets them (they arrived).
  uint64_t TakeDeclaredLost(int64_t first, int64_t end);

  JitterBufferConfig config_;
  std::map<int64_t, Entry> pending_;
  bool started_ = false;
  int64_t next_frame_ = 0;   // unwrapped number of the next frame to release
  bool gap_pending_ = false;
  std::array<Micros, kHistory> transit_{};
  size_t history_count_ = 0;
  size_t history_next_ = 0;
  Micros base_us_ = 0;
  Micros delay_us_;
  Micros last_update_us_ = 0;
  Micros frame_interval_us_ = 0;
  std::array<int64_t, kHistory> released_{};  // first frames released (or late) recently
  size_t released_next_ = 0;
  size_t released_count_ = 0;
  struct Range {
    int64_t begin = 0, end = 0;  // frames [begin, end), unwrapped
  };
  std::array<Range, kHistory> lost_{};  // gaps declared lost recently
  size_t lost_next_ = 0;
  Counters counters_;
};

}  // namespace mimic
