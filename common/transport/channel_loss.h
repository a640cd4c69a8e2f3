// ChannelLossMeter: the loss of the path itself, before any repair, as a
// receiver sees it from the sender's first copy of each frame (a
// FramePacket's own bundle; neither its redundant copies nor a repeat of
// the packet). The playout counters cannot say this: redundancy and
// repeats fill the holes they count, so protection sized on them would see
// no loss, switch itself off, and let the loss through again.
//
//   frames()       frame numbers from the first packet's first frame to the
//                  newest packet's end
//   frames_lost()  of those, the ones no first copy has carried so far: a
//                  packet that turns up late (reordered) gives its frames
//                  back; a second copy of one does not count twice
//
// Frame numbers come from the network: a packet more than kMaxJump frames
// from the newest restarts the count from it (a sender that jumped, or a
// forged number), so no single packet can report a burst of loss.
//
// Units: frames. Thread-safety: none; one instance per session.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace mimic {

class ChannelLossMeter {
 public:
  static constexpr int64_t kMaxJump = 1024;

  void Reset() { *this = ChannelLossMeter(); }
  void OnFirstCopy(uint32_t first_frame, uint32_t frame_count);

  uint64_t frames() const { return frames_; }
  uint64_t frames_lost() const { return lost_; }

 private:
  bool Seen(int64_t first) const;

  bool started_ = false;
  int64_t end_ = 0;  // unwrapped end of the newest first copy
  uint64_t frames_ = 0;
  uint64_t lost_ = 0;
  std::array<int64_t, 64> seen_{};  // first frames of recent first copies
  size_t seen_next_ = 0;
  size_t seen_count_ = 0;
};

}  // namespace mimic
