// mimic-steps: prints common/codec/perceptual_steps.h, the perceptual
// quantiser table computed from the face model (sender/bitrate/step_table.h).
#include <cstdio>

#include "common/base/flags.h"
#include "sender/bitrate/step_table.h"

int main(int argc, char** argv) {
  using namespace mimic;
  bool summary = false;
  Flags flags("mimic-steps", "[--summary]",
              "Prints the perceptual quantiser table (common/codec/perceptual_steps.h)\n"
              "computed from the face model's muscle basis: mm of surface per unit of\n"
              "each control, the quantiser steps and the encoder's dead zones.");
  flags.AddBool("summary", &summary, "a readable table instead of the header");
  return RunMain(flags, argc, argv, [&]() -> StatusOr<int> {
    const StepTable t = ComputeStepTable();
    if (!summary) {
      std::fputs(StepTableHeader(t).c_str(), stdout);
      return 0;
    }
    std::printf("%-28s %10s %7s %10s\n", "control", "mm/unit", "levels", "dead zone");
    for (int c = 0; c < kNumControls; ++c) {
      std::printf("%-28.*s %10.3f %7d %10.5f\n", static_cast<int>(Info(c).name.size()),
                  Info(c).name.data(), t.gain_mm[c], t.levels[c], t.dead_zone[c]);
    }
    return 0;
  });
}
