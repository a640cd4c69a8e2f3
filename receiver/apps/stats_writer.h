// StatsWriter: rewrites the receiver's stats file (WriteFileAtomic) off the
// render thread. WriteFileAtomic fsyncs, which on a busy disk takes up to
// seconds, and the face must keep moving (a render loop that wrote itself
// waited 1-2 s for frames in the call test). Only the newest text is kept;
// a failure is logged once.
//
// Thread-safety: Post from any thread; the writer thread is its own.
#pragma once

#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include "common/base/status.h"

namespace mimic {

class StatsWriter {
 public:
  explicit StatsWriter(std::string path);
  // Finishes the write in progress (a pending newer text is written too).
  ~StatsWriter();
  void Post(std::string text);
  // Waits for the running writes, then writes `text` as the last one (the
  // writer takes no more posts); its error is returned.
  Status Finish(const std::string& text);

 private:
  void Run();

  const std::string path_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::string pending_;       // guarded by mu_
  bool has_pending_ = false;  // guarded by mu_
  bool stop_ = false;         // guarded by mu_
  std::thread thread_;        // last: starts after the members above exist
};

}  // namespace mimic
