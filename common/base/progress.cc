#include "common/base/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace mimic {

ProgressBar::ProgressBar(std::string label, int64_t total)
    : label_(std::move(label)),
      total_(std::max<int64_t>(total, 1)),
      tty_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

ProgressBar::~ProgressBar() {
  if (!finished_) Done();
}

void ProgressBar::Update(int64_t done) {
  done_ = std::clamp<int64_t>(done, 0, total_);
  const auto now = std::chrono::steady_clock::now();
  const int decile = static_cast<int>(done_ * 10 / total_);
  if (tty_) {
    if (now - last_draw_ < std::chrono::milliseconds(100) && done_ < total_) return;
  } else if (decile == last_decile_) {
    return;
  }
  last_decile_ = decile;
  last_draw_ = now;
  Draw(false);
}

void ProgressBar::SetNote(std::string note) {
  if (note == note_ || finished_) return;
  note_ = std::move(note);
  last_decile_ = static_cast<int>(done_ * 10 / total_);
  last_draw_ = std::chrono::steady_clock::now();
  Draw(false);
}

void ProgressBar::Done() {
  if (finished_) return;
  finished_ = true;
  // A log already holds the 100 % line if the last update reached it.
  if (tty_ || last_decile_ != 10) Draw(true);
}

void ProgressBar::Draw(bool final) {
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(done_ * kWidth / total_);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::string bar(filled, '#');
  bar.append(kWidth - filled, '.');
  // On a terminal "\033[K" clears what a longer earlier note left behind.
  std::fprintf(stderr, "%s%s [%s] %3d%%  %lld/%lld  %.1f s%s%s%s%s", tty_ ? "\r" : "",
               label_.c_str(), bar.c_str(), static_cast<int>(done_ * 100 / total_),
               static_cast<long long>(done_), static_cast<long long>(total_), seconds,
               note_.empty() ? "" : "  ", note_.c_str(), tty_ ? "\033[K" : "",
               (tty_ && !final) ? "" : "\n");
  std::fflush(stderr);
}

}  // namespace mimic
