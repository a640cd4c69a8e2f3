// mimic-motor: prints the motor vector table (the protocol's contract) as a
// table or JSON, with the muscle-set id peers must agree on.
#include <cstdio>
#include <string>

#include "common/base/flags.h"
#include "common/motor/motor_set.h"

int main(int argc, char** argv) {
  bool json = false;
  mimic::Flags flags("mimic-motor", "[--json]",
                     "Prints Mimic's motor vector: every control with its index, range,\n"
                     "region, side and mirror partner, and the muscle-set id that the wire\n"
                     "handshake and profile files carry.");
  flags.AddBool("json", &json, "print JSON instead of a table");
  return mimic::RunMain(flags, argc, argv, [&]() -> mimic::StatusOr<int> {
    using namespace mimic;
    if (json) {
      std::printf("{\"muscle_set_id\": %u, \"muscle_set_version\": %u, \"controls\": [\n",
                  MotorSetId(), kMotorSetVersion);
      for (const auto& c : Controls()) {
        std::printf(
            "  {\"index\": %d, \"name\": \"%.*s\", \"min\": %g, \"max\": %g, \"neutral\": %g, "
            "\"region\": \"%s\", \"side\": \"%s\", \"mirror\": %d}%s\n",
            c.index, static_cast<int>(c.name.size()), c.name.data(), c.min, c.max, c.neutral,
            RegionName(c.region), SideName(c.side), c.mirror,
            c.index + 1 < kNumControls ? "," : "");
      }
      std::printf("]}\n");
      return kExitOk;
    }
    std::printf("muscle set id 0x%08x, version %u, %d controls (%d muscles, %d pose)\n\n",
                MotorSetId(), kMotorSetVersion, kNumControls, kNumMuscles, kNumPose);
    std::printf("%3s  %-30s %8s %8s  %-6s %-8s %s\n", "idx", "name", "min", "max", "region",
                "side", "mirror");
    for (const auto& c : Controls()) {
      const auto& m = Info(c.mirror);
      std::printf("%3d  %-30.*s %8.3f %8.3f  %-6s %-8s %.*s\n", c.index,
                  static_cast<int>(c.name.size()), c.name.data(), c.min, c.max,
                  RegionName(c.region), SideName(c.side), static_cast<int>(m.name.size()),
                  m.name.data());
    }
    return kExitOk;
  });
}
