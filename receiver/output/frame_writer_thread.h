// FrameWriterThread: writes a fixed-rate video's runs (FrameRuns) through
// a FrameWriter on a thread of its own, so an encoder slower than the
// render loop (libx264 at 1920x1080 and 60 fps on two shared cores) does
// not hold the loop back: the loop hands over a run and goes on to the
// next render, while the thread writes each run's image once and repeats
// it for the rest of its slots (FrameWriter::Repeat).
//
// When the writer falls behind and `capacity` runs are waiting:
//   kFold (live): the new run is folded into the last (FrameRuns), so the
//     loop never waits and no stale frame queues up; the video keeps every
//     slot, with the frame before repeated in place of the dropped render.
//   kWait (an offline replay): the loop waits for room, so every render is
//     in the file and the file is the same whatever the machine's load.
// The writer's first error stops the thread; Push and Close return it.
//
// Thread-safety: Push, Close and counts() from one thread (the render
// loop's); the writer is used only by the thread once handed over.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>

#include "common/base/status.h"
#include "receiver/output/frame_runs.h"
#include "receiver/output/video_writer.h"

namespace mimic {

class FrameWriterThread {
 public:
  enum class WhenBehind { kFold, kWait };
  static constexpr size_t kDefaultCapacity = 2;

  FrameWriterThread(std::unique_ptr<FrameWriter> writer, WhenBehind when_behind,
                    size_t capacity = kDefaultCapacity);
  // Without Close: drops the waiting runs, finishes the frame being
  // written and destroys the writer (a VideoWriter then removes its file).
  ~FrameWriterThread();
  FrameWriterThread(const FrameWriterThread&) = delete;
  FrameWriterThread& operator=(const FrameWriterThread&) = delete;

  // Hands `run` to the thread (above for a full queue).
  Status Push(FrameRun run);
  // Hands over `last` (waiting for room whatever the policy: it is the
  // newest render), writes every waiting run, then closes the writer.
  Status Close(FrameRun last = {});

  struct Counts {
    int64_t frames_written = 0;  // repeats included
    int64_t images_written = 0;  // runs written: distinct renders in the file
    int64_t renders_folded = 0;  // renders dropped because the writer was behind
    int64_t frames_waiting = 0;  // handed over, not yet written
  };
  Counts counts() const;

 private:
  // Queues `run` (times 0: nothing); `last` marks the end of the video.
  Status Hand(FrameRun run, WhenBehind when_behind, bool last = false);
  void Run();
  // Drops the waiting runs and stops the thread after the frame it writes.
  void Abandon();

  std::unique_ptr<FrameWriter> writer_;
  const WhenBehind when_behind_;
  mutable std::mutex mu_;
  std::condition_variable cv_;  // a run waiting, room, closing, an error
  FrameRuns runs_;              // guarded by mu_
  Status error_;                // guarded by mu_: the writer's first error
  bool failed_ = false;         // guarded by mu_
  bool closing_ = false;        // guarded by mu_
  int64_t frames_handed_ = 0;   // guarded by mu_
  int64_t frames_written_ = 0;  // guarded by mu_
  int64_t images_written_ = 0;  // guarded by mu_
  std::atomic<bool> abandon_{false};
  std::thread thread_;  // last: starts after the members above exist
};

}  // namespace mimic
