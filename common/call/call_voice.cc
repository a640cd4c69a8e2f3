#include "common/call/call_voice.h"

#include "common/base/flags.h"

namespace mimic {

void AddCallVoiceFlags(Flags* flags, CallVoiceFlags* v) {
  flags->AddString("audio-in", &v->input,
                   "your voice: 'device' (the default sound card), 'device:N', or a WAV file",
                   "SPEC");
  flags->AddString("audio-out", &v->output,
                   "the far voice: 'device', 'device:N', or a WAV file written at the end", "SPEC");
  flags->AddString("audio-mode", &v->mode,
                   "speech codec: 3200, 1600, 1300, 700C (Codec2) or opus", "MODE");
  flags->AddBool("no-audio", &v->no_audio, "a call without voice, the face alone");
}

void AppendVoiceArgs(const CallVoiceFlags& v, CallCommands* c) {
  if (v.no_audio) {
    c->sender.push_back("--no-audio");
    c->receiver.push_back("--no-audio");
    return;
  }
  c->sender.insert(c->sender.end(), {"--audio-in", v.input, "--audio-mode", v.mode});
  c->receiver.insert(c->receiver.end(), {"--audio-out", v.output});
}

}  // namespace mimic
