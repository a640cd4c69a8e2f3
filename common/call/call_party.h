// CallParty: one party of a two-party call as two child processes — its
// receiver (mimic-recv: the far face) and its sender (mimic-send: this
// face) — started together and ended together: on Ctrl-C (SIGINT/SIGTERM
// to mimic-call), when the duration runs out, when the peer hangs up (the receiver exits 0 on its
// Bye), or when either child fails.
//
// Exit (docs/exit-codes.md): 0 when the peer hung up or the call is done,
// 130 on Ctrl-C, kUnavailable (1) when a child failed, kInvalidArgument
// (2) when a child refused its options. A child that ends on the SIGINT
// the call sent it (a sender still calibrating when the peer left) ended
// as asked. Both children log on the call's clock (ShareLogClock).
//
// Thread-safety: one call per process (it installs signal handlers).
#pragma once

#include <string>
#include <vector>

#include "common/base/status.h"

namespace mimic {

struct CallCommands {
  std::vector<std::string> receiver;  // argv, [0] the program
  std::vector<std::string> sender;
  std::string listen, peer;  // for the log line
  // The pre-shared key, handed to both children in their environment
  // (MIMIC_KEY), never on their command lines, which `ps` shows everyone.
  std::string key;
  // Hang up this long after the start, calibration included (0: never).
  double duration_s = 0;
};

// The sibling of this program's executable, or `name` (from PATH).
std::string SiblingProgram(const std::string& name);

// Runs both children until the call ends; returns the exit code or the
// Status the call ends with (kInvalidArgument for a negative duration,
// before anything starts).
StatusOr<int> RunCallParty(const CallCommands& commands);

}  // namespace mimic
