// CalibrationFlags: how the sender gets its calibration — one definition of
// the flags for mimic-send and mimic-call (names, defaults, help), so a
// call's sender calibrates exactly as mimic-send would:
//
//   --profile FILE              load a saved profile (no calibration)
//   --save-profile FILE         write the calibration
//   --calibrate-seconds S       label-free, on the input's first S seconds
//                               with a face (default 12)
//   --calibrate                 live, model-driven, in a window, shaped by
//   --target NAME...            the expressions to copy (default: seven),
//   --countdown S, --hold S     seconds to get ready (3) and to hold (2)
//
// mimic-call checks the choice (CheckCalibrationChoice) and hands the
// flags to its mimic-send child (CalibrationArgs).
//
// Thread-safety: plain value and functions of their arguments.
#pragma once

#include <string>
#include <vector>

#include "common/base/flags.h"
#include "common/base/status.h"

namespace mimic {

struct CalibrationFlags {
  std::string profile;
  std::string save_profile;
  double calibrate_seconds = 12.0;
  bool live = false;  // --calibrate
  std::vector<std::string> targets;  // empty: DefaultLiveTargets()
  double countdown_s = 3.0;
  double hold_s = 2.0;
};

void AddCalibrationFlags(Flags& flags, CalibrationFlags* values);

// kInvalidArgument naming the flags when options of another way of
// calibrating than the one chosen are given (they are refused, not
// ignored): --calibrate with --profile or --calibrate-seconds; --profile
// with --calibrate-seconds; --target, --countdown or --hold without
// --calibrate.
Status CheckCalibrationChoice(const Flags& flags, const CalibrationFlags& values);

// The mimic-send arguments for `values`: --countdown and --hold only when
// given, so mimic-send's defaults and settings file apply otherwise;
// --calibrate-seconds for a label-free calibration.
std::vector<std::string> CalibrationArgs(const Flags& flags, const CalibrationFlags& values);

// A number for a child's command line: %.17g, which round-trips a double.
std::string CalibrationNumber(double value);

}  // namespace mimic
