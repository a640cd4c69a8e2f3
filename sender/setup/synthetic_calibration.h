// The synthetic calibration session of mimic-calibrate --synthetic: the
// still-photo synthetic actor (sender/capture/still_actor_source.h)
// performing a scripted model-driven session — neutral, smile and surprise
// at half and full, neutral again (the two expressions the actor renders)
// — with a 0.5 s countdown, 1 s holds and 0.2 s settle, easing from one
// target to the next during each countdown; each frame's label is the
// session's (sender/calib/session.h).
//
// Thread-safety: a value; one owner reads the source.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/base/status.h"
#include "sender/calib/session.h"
#include "sender/calib/targets.h"
#include "sender/capture/source.h"

namespace mimic {

struct SyntheticCalibration {
  std::unique_ptr<Source> source;
  std::vector<CalibrationTarget> targets;
  std::unique_ptr<ModelDrivenSession> session;
  // The target index a frame at `t` seconds is labelled with (-1: none).
  int LabelAt(double t) const { return session->LabelFor(t); }
};

// `still`: the photograph the actor is made from. StillActorSource's errors.
StatusOr<SyntheticCalibration> OpenSyntheticCalibration(const std::string& still);

}  // namespace mimic
