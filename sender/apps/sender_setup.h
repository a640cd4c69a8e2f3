// SenderSetup: everything mimic-send (and mimic-call's sender) needs before
// the first frame is streamed — the opened source, the tracker with its
// views, and the mapper — either loaded from a saved profile or calibrated
// on the first seconds of the input itself.
//
// Calibration on the input (paper §5):
//   - with --segment A-Bs=LABEL flags: model-driven; each segment says which
//     built-in target expression the user was making;
//   - without: user-driven; views are clustered over the calibration span
//     and each view's activations are fitted to the optical flow from the
//     neutral (first) view through the face model's muscle fields.
// A video file is then reopened so the stream starts at its first frame; a
// camera simply continues.
//
// Thread-safety: not thread-safe; called once on the main thread.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/base/flags.h"
#include "common/base/status.h"
#include "proto/mimic/profile.pb.h"
#include "sender/capture/source.h"
#include "sender/map/mapper.h"
#include "sender/track/tracker.h"

namespace mimic {

struct SetupOptions {
  std::string input;          // source spec (OpenSource)
  std::string profile;        // load this profile instead of calibrating
  std::string save_profile;   // write the calibrated profile here
  double calibrate_seconds = 12.0;
  std::vector<std::string> segments;  // model-driven labels (A-Bs=LABEL)
  std::string roi;            // X,Y,W,H initial face window
  std::string coupling = "decoupled";
  double theta = 0.7;
  bool progress = true;
};

void AddSetupFlags(Flags& flags, SetupOptions* options);

struct SenderSetup {
  std::unique_ptr<Source> source;
  std::unique_ptr<Tracker> tracker;
  Mapper mapper;
  profile::Profile profile;
};

StatusOr<SenderSetup> PrepareSender(const SetupOptions& options);

}  // namespace mimic
