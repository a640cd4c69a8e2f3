// ProgressBar: a one-line progress display on stderr for long work
// (calibration, file processing, benchmarks). On a terminal it redraws in
// place ("calibrate [#######.....]  58%  174/300  3.1 s"); when stderr is a
// file or pipe it prints a line at every 10 % so logs stay short. A note
// (SetNote: "waiting for a face…") follows the counts while it is set; in a
// log each change of note prints a line.
//
// Thread-safety: not thread-safe; one owner updates it.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace mimic {

class ProgressBar {
 public:
  ProgressBar(std::string label, int64_t total);
  ~ProgressBar();  // finishes the line if Done() was not called

  void Update(int64_t done);
  // Shown after the counts until changed; "" clears it. Redraws at once.
  void SetNote(std::string note);
  void Done();

 private:
  void Draw(bool final);

  std::string label_;
  std::string note_;
  int64_t total_;
  int64_t done_ = 0;
  int last_decile_ = -1;
  bool tty_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace mimic
