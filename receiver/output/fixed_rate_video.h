// FixedRateVideo: turns frames rendered at irregular times into a video at
// a fixed frame rate whose time axis is the render (playout) clock. Slot k
// of the video stands for time t0 + k·period, t0 being the first frame's
// render time, and shows the latest frame rendered by then: when rendering
// falls behind, the last frame is repeated for the slots it missed, so the
// video's duration is the time that passed, not the number of renders.
//
// The frames go to the file on a thread of their own (FrameWriterThread),
// each with the number of slots it fills: a repeat is a count, so an
// encoder that cannot keep up costs the render loop nothing — live, a
// render handed over while the writer is behind is dropped and the frame
// before it repeated (the file keeps every slot); an offline replay waits
// for the writer instead and keeps every render.
//
// FrameSlots is that bookkeeping alone (no images), for tests and for any
// sink that wants the same rule. A frame is assigned to the slot nearest
// its render time; of several frames in one slot the latest wins.
//
// Units: times in microseconds on the receiver's clock; period > 0.
//
// Thread-safety: not thread-safe; one owner (the render loop). The writer's
// thread is FixedRateVideo's own.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "common/base/clock.h"
#include "common/base/status.h"
#include "common/render/image.h"
#include "receiver/output/frame_writer_thread.h"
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
  using WhenBehind = FrameWriterThread::WhenBehind;

  // Opens the file as VideoWriter::Open does, at 1e6 / period frames a
  // second; `when_behind` as FrameWriterThread's (kFold live, kWait for an
  // offline replay).
  static StatusOr<std::unique_ptr<FixedRateVideo>> Open(const std::string& path,
                                                        const VideoWriterOptions& options,
                                                        WhenBehind when_behind);
  // The same around any writer (tests).
  static std::unique_ptr<FixedRateVideo> Create(std::unique_ptr<FrameWriter> writer,
                                                Micros period_us, WhenBehind when_behind);

  // Holds `frame` as rendered at `t`, handing the frame it supersedes to
  // the writer's thread with the number of slots it stands for. Returns
  // without waiting for the writer (kFold).
  Status Add(RgbImage frame, Micros t);
  // Hands over the held frame, waits for the writer to write everything
  // handed over and finishes the file (VideoWriter::Close).
  Status Close();

  // Frames in the file so far (repeats included).
  int64_t frames_written() const { return writer_.counts().frames_written; }
  // Frames written a second or later time: rendering fell behind, or the
  // render for the slot was dropped because the writer was.
  int64_t frames_repeated() const;
  // Renders dropped because the writer was behind (kFold).
  int64_t renders_dropped() const { return writer_.counts().renders_folded; }
  // Frames handed over and not yet written: how far the writer is behind.
  int64_t frames_waiting() const { return writer_.counts().frames_waiting; }
  const std::string& path() const { return path_; }

 private:
  FixedRateVideo(std::unique_ptr<FrameWriter> writer, Micros period_us, WhenBehind when_behind,
                 std::string path)
      : slots_(period_us), writer_(std::move(writer), when_behind), path_(std::move(path)) {}

  FrameSlots slots_;
  RgbImage held_;
  FrameWriterThread writer_;
  std::string path_;
};

}  // namespace mimic
