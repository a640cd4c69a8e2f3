#include "common/call/call_party.h"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <thread>

#include "common/base/flags.h"
#include "common/base/log.h"
#include "common/transport/key_source.h"

extern char** environ;

namespace mimic {
namespace {

volatile sig_atomic_t g_signal = 0;
void OnSignal(int sig) { g_signal = sig; }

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

// A child being waited for; `interrupted` once the call sent it SIGINT.
struct Child {
  pid_t pid = -1;
  int status = 0;
  bool done = false, interrupted = false;

  void Interrupt() {
    if (done || interrupted) return;
    ::kill(pid, SIGINT);
    interrupted = true;
  }
  bool Reap() {
    if (!done && ::waitpid(pid, &status, WNOHANG) == pid) done = true;
    return done;
  }
  bool Ok() const {
    if (WIFEXITED(status)) return WEXITSTATUS(status) == 0 || WEXITSTATUS(status) == 130;
    return interrupted && WIFSIGNALED(status) && WTERMSIG(status) == SIGINT;
  }
  // A usage error (a value it refuses, say --hold 0) stays one: the call's
  // options were wrong, not the machine.
  bool Refused() const { return WIFEXITED(status) && WEXITSTATUS(status) == kExitUsage; }
};

}  // namespace

std::string SiblingProgram(const std::string& name) {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto candidate = self.parent_path() / name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return name;
}

StatusOr<int> RunCallParty(const CallCommands& c) {
  if (c.duration_s < 0) return InvalidArgument("--duration must be 0 or more seconds");
  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  // Both children's status lines on the call's clock.
  ShareLogClock();
  Child recv, send;
  MIMIC_ASSIGN_OR_RETURN(recv.pid, Spawn(c.receiver, c.key));
  auto sender = Spawn(c.sender, c.key);
  if (!sender.ok()) {
    ::kill(recv.pid, SIGTERM);
    ::waitpid(recv.pid, nullptr, 0);
    return sender.status();
  }
  send.pid = *sender;
  MIMIC_LOG_INFO("call: receiving on %s, sending to %s (sender pid %d, receiver pid %d)",
                 c.listen.c_str(), c.peer.c_str(), send.pid, recv.pid);

  // After our sender is done (--duration), the peer's Bye may lag by the
  // difference in calibration times; past this, hang up regardless.
  constexpr auto kByeGrace = std::chrono::seconds(30);
  const auto call_end = std::chrono::steady_clock::now() +
                        std::chrono::microseconds(static_cast<int64_t>(c.duration_s * 1e6));
  std::chrono::steady_clock::time_point send_done_at;
  bool hung_up = false, peer_left = false;
  while (!(recv.done && send.done)) {
    const auto now = std::chrono::steady_clock::now();
    const bool time_up = c.duration_s > 0 && now >= call_end;
    if (!hung_up && (g_signal != 0 || time_up || (send.done && now - send_done_at > kByeGrace))) {
      MIMIC_LOG_INFO("call: hanging up%s", time_up ? " (--duration)" : "");
      hung_up = true;
      send.Interrupt();
      recv.Interrupt();
    }
    if (!recv.done && recv.Reap()) {
      if (!hung_up) {
        peer_left = WIFEXITED(recv.status) && WEXITSTATUS(recv.status) == 0;
        MIMIC_LOG_INFO("call: %s", peer_left ? "the peer hung up" : "receiver stopped");
      }
      send.Interrupt();
    }
    if (!send.done && send.Reap()) {
      send_done_at = std::chrono::steady_clock::now();
      if (!recv.done && !hung_up && !(WIFEXITED(send.status) && WEXITSTATUS(send.status) == 0)) {
        MIMIC_LOG_WARN("call: sender stopped (exit %d); ending the call",
                       WIFEXITED(send.status) ? WEXITSTATUS(send.status) : -1);
        recv.Interrupt();
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (recv.Refused()) return InvalidArgument("the receiver refused its options (see above)");
  if (send.Refused()) return InvalidArgument("the sender refused its options (see above)");
  if (!recv.Ok()) return Unavailable("receiver failed (see its error above)");
  if (!send.Ok()) return Unavailable("sender failed (see its error above)");
  MIMIC_LOG_INFO("call ended (%s)", g_signal ? "hung up" : peer_left ? "peer left" : "done");
  return g_signal ? kExitInterrupted : kExitOk;
}

}  // namespace mimic
