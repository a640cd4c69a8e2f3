// mimic-call: one party of a two-party Mimic call. Starts this party's
// receiver (mimic-recv: the far face in a window) and sender (mimic-send:
// this face, tracked and streamed to the peer) as child processes, and
// ends both cleanly on Ctrl-C, when the peer leaves, or when either fails.
//
// A call is latency-bound: one frame a packet, each shown as it arrives
// (mimic-recv --playout latest); with voice (call_voice.h, on by default)
// the face waits for its sound. With a display there are two windows: the
// far face with the call's state drawn over it, and your own with the
// tracked regions, view scores and the link's state (mimic-send --preview).
//
// Calibration: --profile loads a saved one; --calibrate runs the live
// model-driven session first (mimic-send --calibrate; --target, --countdown
// and --hold shape it); otherwise the sender calibrates label-free on the
// first --calibrate-seconds of the input, taught by the landmark observer. Options that belong to another
// way of calibrating than the one chosen are refused (exit 2), not ignored.
//
// Exit: 0 when the peer hung up, 130 on Ctrl-C, 1 when a child failed, 2 on
// a usage error (also a child's); the children are run by call_party.h.
// The calibration flags are mimic-send's (sender/setup/calibration_flags.h).
//
//   party A: mimic-call --listen 5004 --peer B_HOST:5004 --camera 0
//   party B: mimic-call --listen 5004 --peer A_HOST:5004 --camera 0
#include <cstdlib>
#include <string>
#include <vector>

#include "common/base/file.h"
#include "common/base/flags.h"
#include "common/call/call_party.h"
#include "common/call/call_voice.h"
#include "common/transport/key_source.h"
#include "sender/map/activation_filter.h"
#include "sender/setup/calibration_flags.h"

namespace mimic {
namespace {

struct Options {
  std::string listen = "5004", peer, key, video, record, name = "mimic", appearance;
  std::string stats_dir, size = "640x480", playout = "latest";
  int64_t camera = -1;
  bool headless = false, preview = true, no_appearance = false;
  double duration = 0, smoothing = kDefaultSmoothing;
  CalibrationFlags calibration;
  KeyFlags key_flags;  // resolved into `key`
  CallVoiceFlags voice;
};

StatusOr<int> Run(Options o, const Flags& flags) {
  if (o.peer.empty()) return InvalidArgument("--peer HOST:PORT is required");
  // Refused here too, before either child starts: the children would
  // refuse it, but only after the receiver had come up.
  MIMIC_RETURN_IF_ERROR(ResolveKey(flags, o.key_flags, &o.key));
  if ((o.camera >= 0) == !o.video.empty()) {
    return InvalidArgument("give exactly one of --camera N and --video FILE");
  }
  MIMIC_RETURN_IF_ERROR(CheckCalibrationChoice(flags, o.calibration));
  // The calibration window is a window; --headless promises none.
  if (o.calibration.live && o.headless) {
    return InvalidArgument("--calibrate opens the calibration window: it cannot be --headless");
  }
  if (!o.headless && !std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY")) {
    return Unavailable("no display for the call's windows (DISPLAY is not set); use --headless");
  }
  CallCommands c;
  c.listen = o.listen.find(':') == std::string::npos ? "0.0.0.0:" + o.listen : o.listen;
  c.peer = o.peer;
  // The children read their own saved settings too; the call's options
  // are passed explicitly so they win.
  c.receiver = {SiblingProgram("mimic-recv"), "--listen", c.listen, "--exit-on-bye", "--name",
                o.name, "--size", o.size, "--playout", o.playout};
  if (!o.headless) c.receiver.push_back("--window");
  c.sender = {SiblingProgram("mimic-send"),
              "--input",
              o.video.empty() ? "camera:" + std::to_string(o.camera) : o.video,
              "--peer",
              o.peer,
              "--name",
              o.name,
              "--bundle",
              "1"};
  if (!o.headless && o.preview) c.sender.push_back("--preview");
  if (flags.Given("smoothing")) {
    c.sender.insert(c.sender.end(), {"--smoothing", CalibrationNumber(o.smoothing)});
  }
  if (!flags.log_level().empty()) {
    for (auto* v : {&c.receiver, &c.sender})
      v->insert(v->end(), {"--log-level", flags.log_level()});
  }
  AppendVoiceArgs(o.voice, &c);
  c.key = o.key;  // in the children's environment, not their argv
  if (!o.stats_dir.empty()) {
    MIMIC_RETURN_IF_ERROR(MakeDirs(o.stats_dir));
    c.receiver.insert(c.receiver.end(), {"--stats-json", o.stats_dir + "/receiver.json"});
    c.sender.insert(c.sender.end(), {"--stats-json", o.stats_dir + "/sender.json"});
  }
  if (!o.record.empty()) c.sender.insert(c.sender.end(), {"--record", o.record});
  if (o.no_appearance && !o.appearance.empty()) {
    return InvalidArgument("give at most one of --no-appearance and --appearance FILE");
  }
  if (o.no_appearance) c.sender.push_back("--no-appearance");
  if (!o.appearance.empty()) c.sender.insert(c.sender.end(), {"--appearance", o.appearance});
  const std::vector<std::string> calibration = CalibrationArgs(flags, o.calibration);
  c.sender.insert(c.sender.end(), calibration.begin(), calibration.end());
  // A video stands in for a camera: it plays on repeat for the call.
  if (!o.video.empty()) c.sender.push_back("--loop");
  c.duration_s = o.duration;
  return RunCallParty(c);
}

}  // namespace
}  // namespace mimic

int main(int argc, char** argv) {
  mimic::Options o;
  mimic::Flags flags("mimic-call",
                     "--listen PORT --peer HOST:PORT (--camera N | --video FILE) [options]",
                     "One party of a two-party Mimic call: shows the far face in a window (the\n"
                     "peer's muscle activations driving the 3-D face) and streams your own face's\n"
                     "activations to the peer. Run the same command on the other machine with the\n"
                     "addresses swapped. Ctrl-C ends the call; so does the peer leaving.");
  flags.AddString("listen", &o.listen, "UDP port (or HOST:PORT) to receive the peer on", "PORT");
  flags.AddString("peer", &o.peer, "the other party's mimic-call address", "HOST:PORT");
  mimic::AddKeyFlags(&flags, &o.key_flags);
  flags.AddInt("camera", &o.camera, "camera index to track your face from");
  flags.AddString("video", &o.video, "a video of your face instead of a camera", "FILE");
  mimic::AddCalibrationFlags(flags, &o.calibration);
  flags.AddDouble("smoothing", &o.smoothing,
                  "smooth your outgoing activations before coding (mimic-send --smoothing): "
                  "0 = off .. 1 = strongest",
                  "S");
  flags.AddString("record", &o.record, "also record your outgoing activations", "FILE");
  flags.AddBool("no-appearance", &o.no_appearance,
                "send no picture of your face: the far side sees the generic face");
  flags.AddString("appearance", &o.appearance,
                  "send this picture (a face photo or an avatar's) as your face instead of the "
                  "camera's",
                  "FILE");
  flags.AddBool("headless", &o.headless, "no windows: render the far face off-screen (tests)");
  flags.AddBool("preview", &o.preview, "show your own face with its tracked regions in a window");
  flags.AddString("size", &o.size, "far-face window size", "WxH");
  flags.AddString("playout", &o.playout,
                  "latest (each frame on arrival, lowest latency) or smooth (jitter buffer, "
                  "interpolated)",
                  "MODE");
  flags.AddString("stats-dir", &o.stats_dir,
                  "write receiver.json and sender.json (counters, latency) here at exit", "DIR");
  flags.AddDouble("duration", &o.duration,
                  "hang up this many seconds after starting, calibration included, whether or "
                  "not a peer came (0 = never)",
                  "S");
  flags.AddString("name", &o.name, "your name, shown to the peer");
  mimic::AddCallVoiceFlags(&flags, &o.voice);
  return mimic::RunMain(flags, argc, argv,
                        [&]() -> mimic::StatusOr<int> { return mimic::Run(o, flags); });
}
