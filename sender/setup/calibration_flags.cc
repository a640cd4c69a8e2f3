#include "sender/setup/calibration_flags.h"

#include <cstdio>

namespace mimic {

std::string CalibrationNumber(double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", value);
  return buf;
}

void AddCalibrationFlags(Flags& flags, CalibrationFlags* c) {
  flags.AddString("profile", &c->profile, "use a saved calibration profile (no calibration)",
                  "FILE");
  flags.AddString("save-profile", &c->save_profile, "write the calibration to this profile",
                  "FILE");
  flags.AddDouble("calibrate-seconds", &c->calibrate_seconds,
                  "without --profile or --calibrate: seconds of frames with the face in view to "
                  "calibrate on automatically (it waits for the face, up to 60 s or 5x this)",
                  "S");
  flags.AddBool("calibrate", &c->live,
                "calibrate live in front of the camera (model-driven): a window shows each "
                "expression to copy with a countdown");
  flags.AddList("target", &c->targets,
                "--calibrate: an expression to copy, in order (default: neutral, smile, "
                "surprise, frown, jaw_open, pucker, blink)",
                "NAME");
  flags.AddDouble("countdown", &c->countdown_s,
                  "--calibrate: seconds to get ready for each expression", "S");
  flags.AddDouble("hold", &c->hold_s,
                  "--calibrate: seconds to hold each expression (the first quarter is not "
                  "recorded)",
                  "S");
}

Status CheckCalibrationChoice(const Flags& flags, const CalibrationFlags& c) {
  if (c.live && !c.profile.empty()) {
    return InvalidArgument("give one of --calibrate and --profile FILE");
  }
  // The live session's length is its targets times (countdown + hold);
  // a span of input seconds means nothing there.
  if (c.live && flags.Given("calibrate-seconds")) {
    return InvalidArgument(
        "--calibrate-seconds is for the automatic calibration; --calibrate takes --target, "
        "--countdown and --hold instead");
  }
  if (!c.profile.empty() && flags.Given("calibrate-seconds")) {
    return InvalidArgument("--profile skips calibration: it takes no --calibrate-seconds");
  }
  if (!c.live && (!c.targets.empty() || flags.Given("countdown") || flags.Given("hold"))) {
    return InvalidArgument(
        "--target, --countdown and --hold shape the live calibration: give them with "
        "--calibrate");
  }
  return Status::Ok();
}

std::vector<std::string> CalibrationArgs(const Flags& flags, const CalibrationFlags& c) {
  std::vector<std::string> args;
  if (!c.profile.empty()) args.insert(args.end(), {"--profile", c.profile});
  if (!c.save_profile.empty()) args.insert(args.end(), {"--save-profile", c.save_profile});
  if (c.live) {
    args.push_back("--calibrate");
    for (const auto& t : c.targets) args.insert(args.end(), {"--target", t});
    if (flags.Given("countdown"))
      args.insert(args.end(), {"--countdown", CalibrationNumber(c.countdown_s)});
    if (flags.Given("hold")) args.insert(args.end(), {"--hold", CalibrationNumber(c.hold_s)});
  } else if (c.profile.empty()) {
    args.insert(args.end(), {"--calibrate-seconds", CalibrationNumber(c.calibrate_seconds)});
  }
  return args;
}

}  // namespace mimic
