// The voice of a call (issue 19): mimic-call's --audio-in, --audio-out,
// --audio-mode and --no-audio, turned into its children's flags. By
// default a call captures from and plays to the default sound card; a
// party without one gets one warning line from each child and the call
// goes on with the face alone.
//
// Thread-safety: free functions on values.
#pragma once

#include <string>

#include "common/call/call_party.h"

namespace mimic {

struct CallVoiceFlags {
  std::string input = "device", output = "device", mode = "1300";
  bool no_audio = false;
};
class Flags;
void AddCallVoiceFlags(Flags* flags, CallVoiceFlags* voice);
// Adds the sender's --audio-in/--audio-mode and the receiver's --audio-out
// (or --no-audio to both).
void AppendVoiceArgs(const CallVoiceFlags& voice, CallCommands* commands);

}  // namespace mimic
