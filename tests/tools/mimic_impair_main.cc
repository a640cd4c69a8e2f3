// mimic-impair: a UDP impairment relay between a listen address and a target
// (deploy/soak.sh, manual robustness tests). Datagrams from any client go
// to the target; the target's replies go back to the last client. Both
// directions see the same seeded impairments: random loss, periodic loss
// bursts, jitter (uniform extra delay, which also reorders), explicit
// reordering and duplication. Ctrl-C (or --duration) stops it; the
// counters are printed to stdout and optionally written as JSON.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/system/system_error.hpp>

#include "common/base/file.h"
#include "common/base/flags.h"
#include "common/transport/host_port.h"
#include "tests/tools/impairment_relay.h"

namespace mimic {
namespace {
std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop.store(true); }
Status CheckProbability(const char* name, double p) {
  if (p >= 0.0 && p <= 1.0) return Status::Ok();
  return InvalidArgument(std::string("--") + name + " must be in [0, 1], got " +
                         std::to_string(p));
}
}  // namespace
}  // namespace mimic

int main(int argc, char** argv) {
  std::string listen = "127.0.0.1:5005", target = "127.0.0.1:5004", stats_json;
  double loss = 0, dup = 0, reorder = 0, burst_ms = 0, burst_every_ms = 1000, jitter_ms = 0,
         reorder_ms = 40, duration = 0, report_every = 0;
  int64_t seed = 1;
  mimic::Flags flags(
      "mimic-impair", "--listen [HOST:]PORT --target HOST:PORT [impairments]",
      "Relays UDP datagrams between a listen address and a target, damaging them\n"
      "like a bad network: loss, loss bursts, jitter, reordering, duplication\n"
      "(deterministic for a given --seed). Ctrl-C stops it and prints the counts.");
  flags.AddString("listen", &listen, "address clients send to", "[HOST:]PORT");
  flags.AddString("target", &target, "address datagrams are forwarded to", "HOST:PORT");
  flags.AddDouble("loss", &loss, "independent drop probability per datagram", "P");
  flags.AddDouble("burst-ms", &burst_ms, "drop everything for this long...", "MS");
  flags.AddDouble("burst-every-ms", &burst_every_ms, "...once in every period of this length", "MS");
  flags.AddDouble("jitter-ms", &jitter_ms, "uniform extra delay 0..MS per datagram", "MS");
  flags.AddDouble("dup", &dup, "probability of sending a second copy", "P");
  flags.AddDouble("reorder", &reorder, "probability of holding a datagram back...", "P");
  flags.AddDouble("reorder-ms", &reorder_ms, "...by this long, so later ones overtake it", "MS");
  flags.AddInt("seed", &seed, "random seed");
  flags.AddDouble("duration", &duration, "stop after this many seconds (0 = until Ctrl-C)", "S");
  flags.AddDouble("report-every", &report_every, "print the counters every S seconds (0 = only at exit)", "S");
  flags.AddString("stats-json", &stats_json, "write the counters as JSON at exit", "FILE");
  return mimic::RunMain(flags, argc, argv, [&]() -> mimic::StatusOr<int> {
    using namespace mimic;
    for (const auto& [name, p] : {std::pair{"loss", loss}, {"dup", dup}, {"reorder", reorder}}) {
      if (Status s = CheckProbability(name, p); !s.ok()) return s;
    }
    if (burst_ms < 0 || burst_every_ms <= 0 || burst_ms > burst_every_ms || jitter_ms < 0 ||
        reorder_ms < 0 || duration < 0 || report_every < 0) {
      return Status(StatusCode::kInvalidArgument,
                    "times must be >= 0 and --burst-ms <= --burst-every-ms");
    }
    // Numeric hosts only, so the relay never blocks on name resolution; a
    // bare PORT is on loopback.
    const HostPortRules rules{.default_host = "127.0.0.1", .allow_port_zero = true};
    StatusOr<PeerAddress> listen_addr = ParseNumericHostPort(listen, rules);
    if (!listen_addr.ok()) return listen_addr.status().WithContext("--listen");
    StatusOr<PeerAddress> target_addr = ParseNumericHostPort(target, rules);
    if (!target_addr.ok()) return target_addr.status().WithContext("--target");

    Impairment imp;
    imp.loss = loss;
    imp.duplicate = dup;
    imp.reorder = reorder;
    imp.reorder_delay_us = static_cast<Micros>(reorder_ms * 1000.0);
    imp.max_delay_us = static_cast<Micros>(jitter_ms * 1000.0);
    if (burst_ms > 0) {
      imp.burst_us = static_cast<Micros>(burst_ms * 1000.0);
      imp.burst_period_us = static_cast<Micros>(burst_every_ms * 1000.0);
    }

    struct sigaction sa {};
    sa.sa_handler = OnSignal;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);

    // The relay runs on one io thread; this thread reports and waits for
    // the end.
    boost::asio::io_context io;
    std::unique_ptr<ImpairmentRelay> relay;
    try {
      relay = std::make_unique<ImpairmentRelay>(io, *listen_addr, *target_addr,
                                                static_cast<uint64_t>(seed));
    } catch (const boost::system::system_error& e) {
      return Status(StatusCode::kUnavailable, "cannot listen on " + listen + ": " + e.what());
    }
    relay->SetImpairment(imp);
    std::fprintf(stderr, "mimic-impair: %s -> %s (loss %.3g, burst %g/%g ms, jitter %g ms, "
                 "reorder %.3g, dup %.3g, seed %lld)\n",
                 listen.c_str(), target.c_str(), loss, burst_ms, burst_every_ms, jitter_ms,
                 reorder, dup, static_cast<long long>(seed));

    auto print = [&](const RelayStats& s) {
      std::printf("forwarded %llu dropped %llu duplicated %llu reordered %llu\n",
                  static_cast<unsigned long long>(s.forwarded),
                  static_cast<unsigned long long>(s.dropped),
                  static_cast<unsigned long long>(s.duplicated),
                  static_cast<unsigned long long>(s.reordered));
      std::fflush(stdout);
    };
    auto work = boost::asio::make_work_guard(io);
    std::thread io_thread([&io] { io.run(); });
    const auto start = std::chrono::steady_clock::now();
    auto last_report = start;
    while (!g_stop.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      const auto now = std::chrono::steady_clock::now();
      if (duration > 0 && std::chrono::duration<double>(now - start).count() >= duration) break;
      if (report_every > 0 && std::chrono::duration<double>(now - last_report).count() >= report_every) {
        print(relay->stats());
        last_report = now;
      }
    }
    const bool interrupted = g_stop.load();
    const RelayStats final_stats = relay->stats();
    io.stop();
    io_thread.join();
    relay.reset();  // closes the socket
    print(final_stats);
    if (!stats_json.empty()) {
      char json[384];
      std::snprintf(json, sizeof(json),
                    "{\"forwarded\": %llu, \"dropped\": %llu, \"duplicated\": %llu, "
                    "\"reordered\": %llu, \"to_receiver_datagrams\": %llu, "
                    "\"to_receiver_bytes\": %llu}\n",
                    static_cast<unsigned long long>(final_stats.forwarded),
                    static_cast<unsigned long long>(final_stats.dropped),
                    static_cast<unsigned long long>(final_stats.duplicated),
                    static_cast<unsigned long long>(final_stats.reordered),
                    static_cast<unsigned long long>(final_stats.to_receiver_datagrams),
                    static_cast<unsigned long long>(final_stats.to_receiver_bytes));
      if (Status s = WriteFileAtomic(stats_json, json); !s.ok()) return s;
    }
    return interrupted ? kExitInterrupted : kExitOk;
  });
}
