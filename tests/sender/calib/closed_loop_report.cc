// mimic-closed-loop-report: runs the closed-loop accuracy check (the
// clips of closed_loop_clips.h: calibrate model-driven on one clip, test
// on another with head motion, lighting and noise) and writes the figures
// as a JSON list of {"name", "value", "unit"} for deploy/bench.sh:
// accuracy.synthetic_rmse, and per control accuracy.<control>_rmse and
// accuracy.<control>_corr for the controls the actor renders.
#include <cstdio>
#include <string>

#include "common/base/file.h"
#include "common/base/flags.h"
#include "tests/sender/calib/actor_clips.h"
#include "tests/sender/calib/closed_loop_clips.h"

int main(int argc, char** argv) {
  std::string out;
  std::string coupling = "decoupled";
  std::string actor = "face_model";
  mimic::Flags flags("mimic-closed-loop-report", "--out FILE.json",
                     "Closed-loop accuracy on the synthetic actor, as bench JSON.");
  flags.AddString("out", &out, "JSON file to write", "FILE");
  flags.AddString("coupling", &coupling, "decoupled or full_face", "MODE");
  flags.AddString("actor", &actor,
                  "face_model (rendered face, needs a display) or still (photo with drawn lids)",
                  "NAME");
  return mimic::RunMain(flags, argc, argv, [&]() -> mimic::StatusOr<int> {
    using namespace mimic;
    if (out.empty()) return InvalidArgument("--out is required");
    CalibratorOptions o;
    o.coupling = coupling == "full_face" ? Coupling::kFullFace : Coupling::kDecoupled;
    mimic::testing::LoopStats s;
    std::string prefix = "accuracy.";
    if (actor == "face_model") {
      MIMIC_ASSIGN_OR_RETURN(s, mimic::testing::RunActorClosedLoop(o));
    } else if (actor == "still") {
      o.tracker.roi = mimic::testing::RoiOf(mimic::testing::Neutral());
      MIMIC_ASSIGN_OR_RETURN(auto r, mimic::testing::RunClosedLoopClips(o));
      s = std::move(r.stats);
      prefix += "still_";
    } else {
      return InvalidArgument("--actor must be face_model or still");
    }
    if (o.coupling == Coupling::kFullFace) prefix += "full_face_";
    std::string json = "[\n";
    char line[256];
    auto add = [&](const std::string& name, double v, const char* unit, bool last = false) {
      std::snprintf(line, sizeof(line), "  {\"name\": \"%s\", \"value\": %.4f, \"unit\": \"%s\"}%s\n",
                    name.c_str(), v, unit, last ? "" : ",");
      json += line;
    };
    add(prefix + "synthetic_rmse", s.rmse, "activation");
    add(prefix + "synthetic_lost_frames", s.lost, "frames");
    const int controls[] = {kJawOpen, kZygomaticMajorL, kZygomaticMajorR, kFrontalisInnerL,
                            kFrontalisInnerR, kUpperEyelidL, kUpperEyelidR};
    for (size_t i = 0; i < std::size(controls); ++i) {
      const std::string name(Info(controls[i]).name);
      add(prefix + name + "_rmse", s.control_rmse[controls[i]], "activation");
      add(prefix + name + "_corr", s.CorrelationOf(controls[i]), "ratio",
          i + 1 == std::size(controls));
    }
    json += "]\n";
    MIMIC_RETURN_IF_ERROR(WriteFileAtomic(out, json));
    mimic::testing::PrintStats("closed loop", s, {kJawOpen, kZygomaticMajorL, kFrontalisInnerL,
                                           kUpperEyelidL, kUpperEyelidR});
    return kExitOk;
  });
}
