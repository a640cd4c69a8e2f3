// FrameCsv: mimic-send --csv FILE, one row a frame — frame index, the
// frame's time in the input (s), face found (0/1), tracker confidence, the
// view scores X of every region (a region's scores joined by ';') and
// every control of the streamed vector Y (the motor table's names as
// column heads). The file is written to FILE.tmp and renamed on Close, so
// a reader never sees half of it. ReadFrameCsv reads it back
// (mimic-figure2), so the format has one definition.
//
// Thread-safety: not thread-safe; one owner.
#pragma once

#include <array>
#include <fstream>
#include <string>
#include <vector>

#include "common/base/status.h"
#include "common/motor/motor_set.h"
#include "sender/track/perceptual_state.h"

namespace mimic {

class FrameCsv {
 public:
  // kIoError if FILE.tmp cannot be created.
  Status Open(const std::string& path);
  // `media_s`: the frame's time in the input (video time, not processing
  // time). Does nothing unless open.
  void Add(const PerceptualState& state, const MotorVector& y, double media_s);
  // Renames FILE.tmp to FILE; nothing to do unless open.
  Status Close();

 private:
  std::string path_, tmp_;
  std::ofstream out_;
};

// One row as read back.
struct FrameCsvRow {
  int64_t frame = 0;
  double t = 0;  // time_s
  bool found = false;
  std::array<std::vector<double>, kNumFaceRegions> x;
  MotorVector y = NeutralMotorVector();
};

// kNotFound when the file cannot be opened; kCorrupt naming the file and
// line for a missing header, a wrong column count, a malformed number or
// no rows.
StatusOr<std::vector<FrameCsvRow>> ReadFrameCsv(const std::string& path);

}  // namespace mimic
