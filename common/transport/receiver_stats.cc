#include "common/transport/receiver_stats.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "common/base/file.h"

namespace mimic {
namespace {

using Json = nlohmann::ordered_json;

// Rounded to `digits` decimals, so the file reads as the figures mean
// (microseconds of a millisecond, not binary noise).
double Round(double v, int digits) {
  const double scale = std::pow(10.0, digits);
  return std::isfinite(v) ? std::round(v * scale) / scale : 0.0;
}

StatusOr<double> Number(const Json& j, const char* key, bool required, double fallback) {
  const auto it = j.find(key);
  if (it == j.end()) {
    if (required) return Corrupt(std::string("no \"") + key + "\" field");
    return fallback;
  }
  if (!it->is_number()) return Corrupt(std::string("\"") + key + "\" is not a number");
  return it->get<double>();
}

// A required or optional count: a whole number in [0, 1e18].
StatusOr<uint64_t> Count(const Json& j, const char* key, bool required) {
  MIMIC_ASSIGN_OR_RETURN(double v, Number(j, key, required, 0));
  if (!(v >= 0 && v <= 1e18)) {
    return Corrupt(std::string("\"") + key + "\" is not a non-negative number");
  }
  if (v != std::floor(v)) return Corrupt(std::string("\"") + key + "\" is not a whole number");
  return static_cast<uint64_t>(v);
}

}  // namespace

std::string ReceiverStatsToJson(const ReceiverStats& s) {
  Json j;
  j["final"] = s.final;
  j["frames_rendered"] = s.frames_rendered;
  j["seconds"] = Round(s.seconds, 3);
  j["bytes_received"] = s.bytes_received;
  j["payload_bytes_received"] = s.payload_bytes_received;
  j["datagrams_received"] = s.datagrams_received;
  j["bundles_received"] = s.bundles_received;
  j["frames_received"] = s.frames_received;
  j["frames_lost"] = s.frames_lost;
  j["frames_late"] = s.frames_late;
  j["frames_duplicate"] = s.frames_duplicate;
  j["frames_undecodable"] = s.frames_undecodable;
  j["rejected"] = s.rejected;
  j["sessions_opened"] = s.sessions_opened;
  j["latency_samples"] = s.latency_samples;
  j["latency_p50_ms"] = Round(s.latency_p50_ms, 3);
  j["latency_p95_ms"] = Round(s.latency_p95_ms, 3);
  j["latency_max_ms"] = Round(s.latency_max_ms, 3);
  j["playout"] = s.playout;
  j["transit_base_ms"] = Round(s.transit_base_ms, 3);
  j["playout_delay_ms"] = Round(s.playout_delay_ms, 3);
  j["transit_p50_ms"] = Round(s.transit_p50_ms, 3);
  j["transit_p95_ms"] = Round(s.transit_p95_ms, 3);
  j["render_p50_ms"] = Round(s.render_p50_ms, 3);
  j["render_p95_ms"] = Round(s.render_p95_ms, 3);
  j["muscle_range"] = Round(s.muscle_range, 4);
  j["max_frame_gap_ms"] = Round(s.max_frame_gap_ms, 3);
  j["max_frame_gap_at_s"] = Round(s.max_frame_gap_at_s, 3);
  j["frames_not_shown"] = s.frames_not_shown;
  j["bundles_out_of_window"] = s.bundles_out_of_window;
  j["hellos_challenged"] = s.hellos_challenged;
  j["video_start_frame"] = Round(s.video_start_frame, 3);
  j["appearance"] = s.appearance;
  j["appearance_bytes"] = s.appearance_bytes;
  j["appearance_from_cache"] = s.appearance_from_cache;
  j["appearance_ready_ms"] = Round(s.appearance_ready_ms, 3);
  j["appearance_chunks_received"] = s.appearance_chunks_received;
  j["appearance_transfer_bytes"] = s.appearance_transfer_bytes;
  j["appearance_chunks_refused"] = s.appearance_chunks_refused;
  j["appearances_refused"] = s.appearances_refused;
  return j.dump(2) + "\n";
}

StatusOr<ReceiverStats> ParseReceiverStats(const std::string& text) {
  const Json j = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return Corrupt("not a JSON object");
  ReceiverStats s;
  const auto final = j.find("final");
  if (final == j.end()) return Corrupt("no \"final\" field");
  if (!final->is_boolean()) return Corrupt("\"final\" is not true or false");
  s.final = final->get<bool>();
  MIMIC_ASSIGN_OR_RETURN(s.seconds, Number(j, "seconds", true, 0));
  if (!(s.seconds >= 0)) return Corrupt("\"seconds\" is not a non-negative number");
  MIMIC_ASSIGN_OR_RETURN(const uint64_t rendered, Count(j, "frames_rendered", false));
  s.frames_rendered = static_cast<int64_t>(rendered);
  MIMIC_ASSIGN_OR_RETURN(s.bytes_received, Count(j, "bytes_received", true));
  MIMIC_ASSIGN_OR_RETURN(s.payload_bytes_received, Count(j, "payload_bytes_received", true));
  MIMIC_ASSIGN_OR_RETURN(s.datagrams_received, Count(j, "datagrams_received", true));
  MIMIC_ASSIGN_OR_RETURN(s.bundles_received, Count(j, "bundles_received", false));
  MIMIC_ASSIGN_OR_RETURN(s.frames_received, Count(j, "frames_received", true));
  MIMIC_ASSIGN_OR_RETURN(s.frames_lost, Count(j, "frames_lost", true));
  MIMIC_ASSIGN_OR_RETURN(s.frames_late, Count(j, "frames_late", true));
  MIMIC_ASSIGN_OR_RETURN(s.frames_duplicate, Count(j, "frames_duplicate", true));
  MIMIC_ASSIGN_OR_RETURN(s.frames_undecodable, Count(j, "frames_undecodable", true));
  MIMIC_ASSIGN_OR_RETURN(s.rejected, Count(j, "rejected", true));
  MIMIC_ASSIGN_OR_RETURN(s.sessions_opened, Count(j, "sessions_opened", false));
  MIMIC_ASSIGN_OR_RETURN(s.latency_samples, Count(j, "latency_samples", false));
  MIMIC_ASSIGN_OR_RETURN(s.frames_not_shown, Count(j, "frames_not_shown", false));
  MIMIC_ASSIGN_OR_RETURN(s.bundles_out_of_window, Count(j, "bundles_out_of_window", false));
  MIMIC_ASSIGN_OR_RETURN(s.hellos_challenged, Count(j, "hellos_challenged", false));
  MIMIC_ASSIGN_OR_RETURN(s.appearance_bytes, Count(j, "appearance_bytes", false));
  MIMIC_ASSIGN_OR_RETURN(s.appearance_chunks_received,
                         Count(j, "appearance_chunks_received", false));
  MIMIC_ASSIGN_OR_RETURN(s.appearance_transfer_bytes, Count(j, "appearance_transfer_bytes", false));
  MIMIC_ASSIGN_OR_RETURN(s.appearance_chunks_refused, Count(j, "appearance_chunks_refused", false));
  MIMIC_ASSIGN_OR_RETURN(s.appearances_refused, Count(j, "appearances_refused", false));
  if (const auto a = j.find("appearance"); a != j.end() && a->is_string()) {
    s.appearance = a->get<std::string>();
  }
  if (const auto c = j.find("appearance_from_cache"); c != j.end() && c->is_boolean()) {
    s.appearance_from_cache = c->get<bool>();
  }
  struct Field {
    const char* key;
    double* value;
  };
  const Field optional[] = {
      {"latency_p50_ms", &s.latency_p50_ms},       {"latency_p95_ms", &s.latency_p95_ms},
      {"latency_max_ms", &s.latency_max_ms},       {"transit_base_ms", &s.transit_base_ms},
      {"playout_delay_ms", &s.playout_delay_ms},   {"transit_p50_ms", &s.transit_p50_ms},
      {"transit_p95_ms", &s.transit_p95_ms},       {"render_p50_ms", &s.render_p50_ms},
      {"render_p95_ms", &s.render_p95_ms},         {"muscle_range", &s.muscle_range},
      {"max_frame_gap_ms", &s.max_frame_gap_ms},   {"max_frame_gap_at_s", &s.max_frame_gap_at_s},
      {"video_start_frame", &s.video_start_frame}, {"appearance_ready_ms", &s.appearance_ready_ms}};
  for (const Field& f : optional) {
    MIMIC_ASSIGN_OR_RETURN(*f.value, Number(j, f.key, false, *f.value));
  }
  if (const auto p = j.find("playout"); p != j.end() && p->is_string()) {
    s.playout = p->get<std::string>();
  }
  return s;
}

StatusOr<ReceiverStats> ReadReceiverStats(const std::string& path) {
  MIMIC_ASSIGN_OR_RETURN(std::string text, ReadFile(path, 64 << 10));
  auto s = ParseReceiverStats(text);
  if (!s.ok()) return Corrupt(path + ": " + s.status().message());
  return s;
}

}  // namespace mimic
