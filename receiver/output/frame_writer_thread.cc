#include "receiver/output/frame_writer_thread.h"

#include <utility>

namespace mimic {

FrameWriterThread::FrameWriterThread(std::unique_ptr<FrameWriter> writer, WhenBehind when_behind,
                                     size_t capacity)
    : writer_(std::move(writer)),
      when_behind_(when_behind),
      runs_(capacity),
      thread_([this] { Run(); }) {}

FrameWriterThread::~FrameWriterThread() {
  if (thread_.joinable()) Abandon();
}

void FrameWriterThread::Abandon() {
  abandon_ = true;
  {
    std::lock_guard<std::mutex> lock(mu_);
    closing_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

Status FrameWriterThread::Push(FrameRun run) { return Hand(std::move(run), when_behind_); }

Status FrameWriterThread::Hand(FrameRun run, WhenBehind when_behind, bool last) {
  std::unique_lock<std::mutex> lock(mu_);
  if (closing_) return Internal("video: frame after close");
  if (run.times > 0) {
    if (when_behind == WhenBehind::kWait) {
      cv_.wait(lock, [this] { return failed_ || !runs_.full(); });
    }
    if (failed_) return error_;
    frames_handed_ += run.times;
    runs_.Push(std::move(run));
  }
  if (last) closing_ = true;
  lock.unlock();
  cv_.notify_all();
  return Status::Ok();
}

Status FrameWriterThread::Close(FrameRun last) {
  if (!thread_.joinable()) return Internal("video: closed twice");
  const Status handed = Hand(std::move(last), WhenBehind::kWait, /*last=*/true);
  if (!handed.ok()) {
    Abandon();
    return handed;
  }
  thread_.join();
  if (failed_) return error_;
  return writer_->Close();
}

FrameWriterThread::Counts FrameWriterThread::counts() const {
  std::lock_guard<std::mutex> lock(mu_);
  return {.frames_written = frames_written_,
          .images_written = images_written_,
          .renders_folded = runs_.folded(),
          .frames_waiting = frames_handed_ - frames_written_};
}

void FrameWriterThread::Run() {
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    cv_.wait(lock, [this] { return closing_ || !runs_.empty(); });
    std::optional<FrameRun> run = runs_.Pop();
    if (!run || abandon_) return;
    lock.unlock();
    cv_.notify_all();  // room for a waiting Push
    Status s;
    int64_t written = 0;
    // The image once, then repeats: a count, not a copy.
    while (written < run->times && !abandon_) {
      s = written == 0 ? writer_->Write(run->image) : writer_->Repeat();
      if (!s.ok()) break;
      ++written;
    }
    lock.lock();
    frames_written_ += written;
    ++images_written_;
    if (!s.ok()) {
      error_ = s;
      failed_ = true;
      lock.unlock();
      cv_.notify_all();
      return;
    }
  }
}

}  // namespace mimic
