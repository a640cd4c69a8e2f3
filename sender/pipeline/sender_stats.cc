#include "sender/pipeline/sender_stats.h"

#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

namespace mimic {
namespace {

double Rounded(double v, double scale) { return std::round(v * scale) / scale; }

}  // namespace

std::string SenderStatsToJson(const SenderStats& s) {
  nlohmann::ordered_json j;
  j["frames"] = s.frames;
  j["seconds"] = Rounded(s.seconds(), 1e3);
  j["face_found_fraction"] = Rounded(s.face_found_fraction(), 1e4);
  j["analysis_ms_per_frame"] = Rounded(s.analysis_ms_per_frame(), 1e4);
  j["payload_bytes"] = s.payload_bytes;
  j["packets"] = s.packets;
  j["payload_kbps"] = Rounded(s.payload_kbps(), 1e4);
  j["analysis_cpu_ms_per_frame"] = Rounded(s.analysis_cpu_ms_per_frame(), 1e4);
  j["analysis_p50_ms"] = Rounded(s.analysis_p50_us / 1000.0, 1e4);
  j["analysis_p95_ms"] = Rounded(s.analysis_p95_us / 1000.0, 1e4);
  j["wait_ms_per_frame"] = Rounded(s.wait_ms_per_frame(), 1e4);
  return j.dump(2) + "\n";
}

std::string SenderStatsSummary(const SenderStats& s) {
  char line[256];
  std::snprintf(line, sizeof line,
                "sent %lld frames (%.1f s of video), face found in %.1f %%, analysis %.2f "
                "ms/frame, payload %.2f kbit/s in %lld packets",
                static_cast<long long>(s.frames), s.seconds(), 100.0 * s.face_found_fraction(),
                s.analysis_ms_per_frame(), s.payload_kbps(), static_cast<long long>(s.packets));
  return line;
}

}  // namespace mimic
