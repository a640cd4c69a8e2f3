// ExpressionReadout: names the calibrated expression nearest to the face's
// current muscle state, with a confidence — the paper's "personalized
// interfaces which sense a user's emotional state". Nearest by Euclidean
// distance over the 24 muscle controls among the named presets
// (common/face/expressions.h, the same targets calibration uses);
// confidence = 1 - d_nearest / d_second (0 when two are equally near, 1 on
// an exact match), so it says how clearly one expression wins.
//
// Thread-safety: immutable after construction.
#pragma once

#include <string>
#include <vector>

#include "common/face/expressions.h"
#include "common/motor/motor_set.h"
#include "receiver/playout/playout.h"

namespace mimic {

struct ExpressionReading {
  std::string name;
  float distance = 0.0f;
  float confidence = 0.0f;
};

class ExpressionReadout {
 public:
  ExpressionReadout();
  explicit ExpressionReadout(std::vector<Expression> expressions);
  ExpressionReading Read(const MotorVector& y) const;
  // Read(y) as one JSON line (no newline), as mimic-recv --expressions
  // prints it: {"t_ms": …, "expression": …, "confidence": …, "state": …}.
  std::string JsonLine(const MotorVector& y, const char* state, double t_ms) const;
  // Prints JsonLine of `frame` at `since_start_us` on stdout and flushes:
  // ReceiverOptions::on_frame for mimic-recv --expressions.
  void Print(const RenderedFrame& frame, Micros since_start_us) const;

 private:
  std::vector<Expression> expressions_;
};

}  // namespace mimic
