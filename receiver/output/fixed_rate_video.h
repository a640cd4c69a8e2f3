// FixedRateVideo: turns frames rendered at irregular times into a video at
// a fixed frame rate whose time axis is the render (playout) clock. Slot k
// of the video stands for time t0 + k·period, t0 being the first frame's
// render time, and shows the latest frame rendered by then: when rendering
// falls behind, the last frame is repeated for the slots it missed, so the
// video's duration is the time that passed, not the number of renders.
//
// FrameSlots is that bookkeeping alone (no images), for tests and for any
// sink that wants the same rule. A frame is assigned to the slot nearest
// its render time; of several frames in one slot the latest wins.
//
// Units: times in microseconds on the receiver's clock; period > 0.
//
// Thread-safety: not thread-safe; one owner.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>

#include "common/base/clock.h"
#include "common/base/status.h"
#include "common/render/image.h"
#include "receiver/output/video_writer.h"

namespace mimic {

class FrameSlots {
 public:
  explicit FrameSlots(Micros period_us);

  // A frame rendered at `t` becomes the held frame. Returns how many slots
  // the previously held frame fills now that it is superseded: 0 for the
  // first frame and for a frame in the same slot as the held one (which it
  // replaces), 1 + the number of slots skipped otherwise. A frame earlier
  // than the held one's slot is treated as in that slot.
  int64_t Hold(Micros t);
  // At the end: slots the held frame fills (1, or 0 if nothing was held).
  int64_t Finish();

  Micros period_us() const { return period_; }
  // Slots handed out so far (by Hold and Finish).
  int64_t slots_emitted() const { return emitted_; }

 private:
  Micros period_;
  std::optional<Micros> t0_;
  int64_t held_slot_ = -1;  // -1: nothing held
  int64_t emitted_ = 0;
};

class FixedRateVideo {
 public:
  // Opens the file as VideoWriter::Open does, at 1e6 / period frames a second.
  static StatusOr<std::unique_ptr<FixedRateVideo>> Open(const std::string& path,
                                                        const VideoWriterOptions& options);

  // Holds `frame` as rendered at `t`, writing the frame it supersedes to
  // every slot that frame stands for.
  Status Add(const RgbImage& frame, Micros t);
  // Writes the held frame and finishes the file (VideoWriter::Close).
  Status Close();

  // Frames in the file so far (repeats included).
  int64_t frames_written() const { return writer_->frames_written(); }
  // Frames written a second or later time because rendering fell behind.
  int64_t frames_repeated() const { return repeated_; }
  const std::string& path() const { return writer_->path(); }

 private:
  FixedRateVideo(std::unique_ptr<VideoWriter> writer, Micros period_us)
      : writer_(std::move(writer)), slots_(period_us) {}
  Status WriteHeld(int64_t times);

  std::unique_ptr<VideoWriter> writer_;
  FrameSlots slots_;
  RgbImage held_;
  int64_t repeated_ = 0;
};

}  // namespace mimic
