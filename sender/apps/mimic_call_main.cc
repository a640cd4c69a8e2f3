// mimic-call: one party of a two-party Mimic call. Starts this party's
// receiver (mimic-recv: the far face in a window) and sender (mimic-send:
// this face, tracked and streamed to the peer) as child processes, and
// ends both cleanly on Ctrl-C, when the peer leaves, or when either fails.
//
// A call is latency-bound, so the sender sends one frame a packet and the
// receiver shows each frame as it arrives (mimic-recv --playout latest).
// With a display there are two windows: the far face, and your own face
// with the tracked regions (mimic-send --preview).
//
// Calibration: --profile loads a saved one; --calibrate runs the live
// model-driven session first (mimic-send --calibrate; --target, --countdown
// and --hold shape it); otherwise the sender calibrates user-driven on the
// first --calibrate-seconds of the input. Options that belong to another
// way of calibrating than the one chosen are refused (exit 2), not ignored.
//
// Exit: 0 when the peer hung up, 130 on Ctrl-C, 1 when a child failed,
// 2 on a usage error (also a child's: a value only it checks).
//
//   party A: mimic-call --listen 5004 --peer B_HOST:5004 --camera 0
//   party B: mimic-call --listen 5004 --peer A_HOST:5004 --camera 0
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "common/base/file.h"
#include "common/base/flags.h"
#include "common/base/log.h"
#include "common/transport/key_source.h"
#include "sender/map/activation_filter.h"

extern char** environ;

namespace mimic {
namespace {

volatile sig_atomic_t g_signal = 0;
void OnSignal(int sig) { g_signal = sig; }

std::string SiblingProgram(const std::string& name) {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto candidate = self.parent_path() / name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return name;  // from PATH
}

// Formats a number for a child's command line; %.17g round-trips a double.
std::string Number(double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", value);
  return buf;
}

// The key goes in the child's environment (MIMIC_KEY), never its argv,
// which every user on the machine can read in `ps`.
StatusOr<pid_t> Spawn(const std::vector<std::string>& args, const std::string& key) {
  std::vector<char*> argv, envp;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const std::vector<std::string> env = EnvironmentWithKey(environ, key);
  for (const auto& e : env) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, args[0].c_str(), nullptr, nullptr, argv.data(), envp.data());
  if (rc != 0) return IoError("cannot start " + args[0] + ": " + std::strerror(rc));
  return pid;
}

}  // namespace
}  // namespace mimic

int main(int argc, char** argv) {
  std::string listen = "5004", peer, key, video, profile, save_profile, record, name = "mimic";
  std::string stats_dir, size = "640x480", playout = "latest";
  int64_t camera = -1;
  bool headless = false, preview = true, calibrate = false;
  double duration = 0, calibrate_seconds = 12;
  double countdown = 3, hold = 2;
  double smoothing = mimic::kDefaultSmoothing;
  std::vector<std::string> targets;
  mimic::Flags flags(
      "mimic-call", "--listen PORT --peer HOST:PORT (--camera N | --video FILE) [options]",
      "One party of a two-party Mimic call: shows the far face in a window (the\n"
      "peer's muscle activations driving the 3-D face) and streams your own face's\n"
      "activations to the peer. Run the same command on the other machine with the\n"
      "addresses swapped. Ctrl-C ends the call; so does the peer leaving.");
  flags.AddString("listen", &listen, "UDP port (or HOST:PORT) to receive the peer on", "PORT");
  flags.AddString("peer", &peer, "the other party's mimic-call address", "HOST:PORT");
  mimic::KeyFlags key_flags;
  mimic::AddKeyFlags(&flags, &key_flags);
  flags.AddInt("camera", &camera, "camera index to track your face from");
  flags.AddString("video", &video, "a video of your face instead of a camera", "FILE");
  flags.AddString("profile", &profile, "saved calibration profile (skips calibration)", "FILE");
  flags.AddString("save-profile", &save_profile, "save the calibration for next time", "FILE");
  flags.AddDouble("calibrate-seconds", &calibrate_seconds,
                  "without --profile or --calibrate: seconds of your face to calibrate on "
                  "automatically (user-driven)",
                  "S");
  flags.AddBool("calibrate", &calibrate,
                "calibrate live first: a window shows each expression to copy, with a "
                "countdown (mimic-send --calibrate), then the call streams with that profile");
  flags.AddList("target", &targets,
                "--calibrate: an expression to copy, in order (mimic-send --target; default: "
                "mimic-send's seven)",
                "NAME");
  flags.AddDouble("countdown", &countdown,
                  "--calibrate: seconds to get ready for each expression (mimic-send --countdown)",
                  "S");
  flags.AddDouble("hold", &hold, "--calibrate: seconds to hold each expression (mimic-send --hold)",
                  "S");
  flags.AddDouble("smoothing", &smoothing,
                  "smooth your outgoing activations before coding (mimic-send --smoothing): "
                  "0 = off .. 1 = strongest",
                  "S");
  flags.AddString("record", &record, "also record your outgoing activations", "FILE");
  flags.AddBool("headless", &headless, "no windows: render the far face off-screen (tests)");
  flags.AddBool("preview", &preview, "show your own face with its tracked regions in a window");
  flags.AddString("size", &size, "far-face window size", "WxH");
  flags.AddString("playout", &playout,
                  "latest (each frame on arrival, lowest latency) or smooth (jitter buffer, "
                  "interpolated)",
                  "MODE");
  flags.AddString("stats-dir", &stats_dir,
                  "write receiver.json and sender.json (counters, latency) here at exit", "DIR");
  flags.AddDouble("duration", &duration,
                  "hang up this many seconds after starting, calibration included, whether or "
                  "not a peer came (0 = never)",
                  "S");
  flags.AddString("name", &name, "your name, shown to the peer");
  return mimic::RunMain(flags, argc, argv, [&]() -> mimic::StatusOr<int> {
    using namespace mimic;
    if (peer.empty()) return InvalidArgument("--peer HOST:PORT is required");
    // Refused here too, before either child starts: the children would
    // refuse it, but only after the receiver had come up.
    MIMIC_RETURN_IF_ERROR(ResolveKey(flags, key_flags, &key));
    if ((camera >= 0) == !video.empty()) {
      return InvalidArgument("give exactly one of --camera N and --video FILE");
    }
    if (calibrate && !profile.empty()) {
      return InvalidArgument("give one of --calibrate and --profile FILE");
    }
    // The live session's length is its targets times (countdown + hold);
    // a span of input seconds means nothing there.
    if (calibrate && flags.Given("calibrate-seconds")) {
      return InvalidArgument(
          "--calibrate-seconds is for the automatic calibration; --calibrate takes --target, "
          "--countdown and --hold instead");
    }
    if (!profile.empty() && flags.Given("calibrate-seconds")) {
      return InvalidArgument("--profile skips calibration: it takes no --calibrate-seconds");
    }
    if (!calibrate && (!targets.empty() || flags.Given("countdown") || flags.Given("hold"))) {
      return InvalidArgument(
          "--target, --countdown and --hold shape the live calibration: "
          "give them with --calibrate");
    }
    // The calibration window is a window; --headless promises none.
    if (calibrate && headless) {
      return InvalidArgument("--calibrate opens the calibration window: it cannot be --headless");
    }
    if (!headless && std::getenv("DISPLAY") == nullptr && std::getenv("WAYLAND_DISPLAY") == nullptr) {
      return Unavailable("no display for the call's windows (DISPLAY is not set); use --headless");
    }
    std::string listen_spec = listen.find(':') == std::string::npos ? "0.0.0.0:" + listen : listen;
    // The children read their own saved settings too; the call's options
    // are passed explicitly so they win.
    std::vector<std::string> recv = {SiblingProgram("mimic-recv"), "--listen", listen_spec,
                                     "--exit-on-bye", "--name", name, "--size", size,
                                     "--playout", playout};
    if (!headless) recv.push_back("--window");
    std::vector<std::string> send = {SiblingProgram("mimic-send"),
                                     "--input", video.empty() ? "camera:" + std::to_string(camera)
                                                              : video,
                                     "--peer", peer, "--name", name, "--bundle", "1"};
    if (!headless && preview) send.push_back("--preview");
    if (flags.Given("smoothing")) send.insert(send.end(), {"--smoothing", Number(smoothing)});
    if (!flags.log_level().empty()) {
      for (auto* v : {&recv, &send}) v->insert(v->end(), {"--log-level", flags.log_level()});
    }
    if (!stats_dir.empty()) {
      MIMIC_RETURN_IF_ERROR(MakeDirs(stats_dir));
      recv.insert(recv.end(), {"--stats-json", stats_dir + "/receiver.json"});
      send.insert(send.end(), {"--stats-json", stats_dir + "/sender.json"});
    }
    if (!profile.empty()) send.insert(send.end(), {"--profile", profile});
    if (!save_profile.empty()) send.insert(send.end(), {"--save-profile", save_profile});
    if (!record.empty()) send.insert(send.end(), {"--record", record});
    if (calibrate) {
      send.push_back("--calibrate");
      for (const auto& t : targets) send.insert(send.end(), {"--target", t});
      // Passed on only when given, so mimic-send's defaults and settings
      // file still apply otherwise.
      if (flags.Given("countdown")) send.insert(send.end(), {"--countdown", Number(countdown)});
      if (flags.Given("hold")) send.insert(send.end(), {"--hold", Number(hold)});
    } else if (profile.empty()) {
      send.insert(send.end(), {"--calibrate-seconds", Number(calibrate_seconds)});
    }
    // A video stands in for a camera: it plays on repeat for the call.
    if (!video.empty()) send.push_back("--loop");
    if (duration < 0) return InvalidArgument("--duration must be 0 or more seconds");
    // Both children's status lines on the call's clock.
    ShareLogClock();

    struct sigaction sa {};
    sa.sa_handler = OnSignal;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);

    MIMIC_ASSIGN_OR_RETURN(pid_t recv_pid, Spawn(recv, key));
    auto sender = Spawn(send, key);
    if (!sender.ok()) {
      ::kill(recv_pid, SIGTERM);
      ::waitpid(recv_pid, nullptr, 0);
      return sender.status();
    }
    pid_t send_pid = *sender;
    MIMIC_LOG_INFO("call: receiving on %s, sending to %s (sender pid %d, receiver pid %d)",
                   listen_spec.c_str(), peer.c_str(), send_pid, recv_pid);

    // After our sender is done (--duration), the peer's Bye may lag by the
    // difference in calibration times; past this, hang up regardless.
    constexpr auto kByeGrace = std::chrono::seconds(30);
    const auto call_start = std::chrono::steady_clock::now();
    const auto call_end = call_start + std::chrono::microseconds(static_cast<int64_t>(duration * 1e6));
    std::chrono::steady_clock::time_point send_done_at;
    int recv_status = 0, send_status = 0;
    bool recv_done = false, send_done = false, hung_up = false, peer_left = false;
    bool send_asked = false, recv_asked = false;  // we sent it SIGINT
    while (!(recv_done && send_done)) {
      const auto now = std::chrono::steady_clock::now();
      const bool time_up = duration > 0 && now >= call_end;
      if (g_signal != 0 || time_up || (send_done && now - send_done_at > kByeGrace)) {
        if (!hung_up) {
          MIMIC_LOG_INFO("call: hanging up%s", time_up ? " (--duration)" : "");
          hung_up = true;
          if (!send_done) send_asked = ::kill(send_pid, SIGINT) == 0;
          if (!recv_done) recv_asked = ::kill(recv_pid, SIGINT) == 0;
        }
      }
      if (!recv_done && ::waitpid(recv_pid, &recv_status, WNOHANG) == recv_pid) {
        recv_done = true;
        if (!hung_up) {
          peer_left = WIFEXITED(recv_status) && WEXITSTATUS(recv_status) == 0;
          MIMIC_LOG_INFO("call: %s", peer_left ? "the peer hung up" : "receiver stopped");
        }
        if (!send_done) send_asked = ::kill(send_pid, SIGINT) == 0;
      }
      if (!send_done && ::waitpid(send_pid, &send_status, WNOHANG) == send_pid) {
        send_done = true;
        send_done_at = std::chrono::steady_clock::now();
        if (!recv_done && (!WIFEXITED(send_status) || WEXITSTATUS(send_status) != 0) &&
            !hung_up) {
          MIMIC_LOG_WARN("call: sender stopped (exit %d); ending the call",
                         WIFEXITED(send_status) ? WEXITSTATUS(send_status) : -1);
          recv_asked = ::kill(recv_pid, SIGINT) == 0;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    // A child still calibrating when we ended it dies of our SIGINT: as asked.
    auto ok = [](int status, bool asked) {
      return (WIFEXITED(status) && (WEXITSTATUS(status) == 0 || WEXITSTATUS(status) == 130)) ||
             (asked && WIFSIGNALED(status) && WTERMSIG(status) == SIGINT);
    };
    // A child's usage error (a value it refuses, say --hold 0) stays one:
    // the call's options were wrong, not the machine.
    auto usage = [](int status) { return WIFEXITED(status) && WEXITSTATUS(status) == kExitUsage; };
    if (usage(recv_status)) return InvalidArgument("the receiver refused its options (see above)");
    if (usage(send_status)) return InvalidArgument("the sender refused its options (see above)");
    if (!ok(recv_status, recv_asked)) return Unavailable("receiver failed (see its error above)");
    if (!ok(send_status, send_asked)) return Unavailable("sender failed (see its error above)");
    MIMIC_LOG_INFO("call ended (%s)", g_signal ? "hung up" : peer_left ? "peer left" : "done");
    return g_signal ? kExitInterrupted : kExitOk;
  });
}
