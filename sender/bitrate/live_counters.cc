#include "sender/bitrate/live_counters.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "common/base/file.h"

namespace mimic {
namespace {

// The value after `"key":` in a flat JSON object of numbers and booleans
// (what mimic-recv writes; nothing here needs a general JSON parser).
StatusOr<double> Number(const std::string& json, const char* key) {
  const std::string quoted = std::string("\"") + key + "\"";
  size_t at = json.find(quoted);
  if (at != std::string::npos) at = json.find(':', at + quoted.size());
  if (at == std::string::npos) return Corrupt(std::string("no \"") + key + "\" field");
  const char* begin = json.c_str() + at + 1;
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end == begin || !std::isfinite(v) || v < 0 || v > 1e18) {
    return Corrupt(std::string("\"") + key + "\" is not a non-negative number");
  }
  return v;
}

StatusOr<uint64_t> Count(const std::string& json, const char* key) {
  MIMIC_ASSIGN_OR_RETURN(double v, Number(json, key));
  if (v != std::floor(v)) return Corrupt(std::string("\"") + key + "\" is not a whole number");
  return static_cast<uint64_t>(v);
}

}  // namespace

StatusOr<LiveCounters> ParseLiveCounters(const std::string& json) {
  LiveCounters c;
  const size_t at = json.find("\"final\"");
  if (at == std::string::npos) return Corrupt("no \"final\" field");
  const size_t colon = json.find(':', at);
  if (colon == std::string::npos) return Corrupt("no \"final\" value");
  const size_t value = json.find_first_not_of(" \t\n", colon + 1);
  if (value != std::string::npos && json.compare(value, 4, "true") == 0) {
    c.final = true;
  } else if (value == std::string::npos || json.compare(value, 5, "false") != 0) {
    return Corrupt("\"final\" is not true or false");
  }
  MIMIC_ASSIGN_OR_RETURN(c.seconds, Number(json, "seconds"));
  MIMIC_ASSIGN_OR_RETURN(c.datagrams_received, Count(json, "datagrams_received"));
  MIMIC_ASSIGN_OR_RETURN(c.bytes_received, Count(json, "bytes_received"));
  MIMIC_ASSIGN_OR_RETURN(c.payload_bytes_received, Count(json, "payload_bytes_received"));
  MIMIC_ASSIGN_OR_RETURN(c.frames_received, Count(json, "frames_received"));
  MIMIC_ASSIGN_OR_RETURN(c.frames_lost, Count(json, "frames_lost"));
  MIMIC_ASSIGN_OR_RETURN(c.frames_late, Count(json, "frames_late"));
  MIMIC_ASSIGN_OR_RETURN(c.frames_duplicate, Count(json, "frames_duplicate"));
  MIMIC_ASSIGN_OR_RETURN(c.frames_undecodable, Count(json, "frames_undecodable"));
  MIMIC_ASSIGN_OR_RETURN(c.rejected, Count(json, "rejected"));
  return c;
}

StatusOr<LiveCounters> ReadLiveCounters(const std::string& path) {
  MIMIC_ASSIGN_OR_RETURN(std::string text, ReadFile(path, 64 << 10));
  auto c = ParseLiveCounters(text);
  if (!c.ok()) return Corrupt(path + ": " + c.status().message());
  return c;
}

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
