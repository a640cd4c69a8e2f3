#include "sender/bitrate/live_counters.h"

#include <cstdio>

namespace mimic {

LiveRates RatesBetween(const LiveCounters& now, const LiveCounters* before) {
  LiveRates r;
  const LiveCounters zero;
  const LiveCounters& b = before ? *before : zero;
  r.seconds = now.seconds - b.seconds;
  // A restarted receiver starts its counters again: no rate across that.
  if (r.seconds <= 0 || now.bytes_received < b.bytes_received ||
      now.datagrams_received < b.datagrams_received) {
    r.seconds = 0;
    return r;
  }
  const double datagrams = static_cast<double>(now.datagrams_received - b.datagrams_received);
  const double bytes = static_cast<double>(now.bytes_received - b.bytes_received);
  const double payload =
      static_cast<double>(now.payload_bytes_received - b.payload_bytes_received);
  r.payload_kbps = payload * 8 / r.seconds / 1000;
  r.wire_kbps_ipv4 = (bytes + 28 * datagrams) * 8 / r.seconds / 1000;
  r.datagrams_per_s = datagrams / r.seconds;
  return r;
}

std::string DescribeLive(const LiveCounters& c, const LiveRates& r) {
  char line[384];
  std::snprintf(line, sizeof(line),
                "t %.1f s | rx %llu lost %llu late %llu dup %llu undecodable %llu rejected %llu | "
                "payload %.3f kbit/s wire %.3f kbit/s IPv4 (%.1f datagrams/s over %.1f s)%s",
                c.seconds, static_cast<unsigned long long>(c.frames_received),
                static_cast<unsigned long long>(c.frames_lost),
                static_cast<unsigned long long>(c.frames_late),
                static_cast<unsigned long long>(c.frames_duplicate),
                static_cast<unsigned long long>(c.frames_undecodable),
                static_cast<unsigned long long>(c.rejected), r.payload_kbps, r.wire_kbps_ipv4,
                r.datagrams_per_s, r.seconds, c.final ? " | receiver ended" : "");
  return line;
}

}  // namespace mimic
