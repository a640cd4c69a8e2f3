#include "sender/bitrate/bitrate_tool.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include <nlohmann/json.hpp>

#include "common/appearance/appearance.h"
#include "common/audio/wav_file.h"
#include "common/base/file.h"
#include "common/base/flags.h"
#include "common/codec/motor_recording.h"
#include "sender/bitrate/appearance_cost.h"
#include "sender/bitrate/live_counters.h"
#include "sender/bitrate/scripted_performance.h"
#include "sender/bitrate/voice_call_report.h"
#include "sender/profile/profile_io.h"
#include "sender/viz/line_chart.h"

namespace mimic {
namespace {

using Json = nlohmann::ordered_json;

// 6 significant digits, as the report has always printed; non-finite as 0.
double Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6g", std::isfinite(v) ? v : 0.0);
  return std::strtod(buf, nullptr);
}

// --counters FILE: the receiver rewrites FILE once a second; one read gives
// the totals and the average rate of its run, --follow a line per rewrite
// with the rate since the previous one.
StatusOr<int> FollowCounters(const std::string& path, bool follow, int64_t lines) {
  if (lines < 0) return InvalidArgument("--lines must be >= 0");
  if (!follow) {
    MIMIC_ASSIGN_OR_RETURN(LiveCounters c, ReadLiveCounters(path));
    std::printf("%s\n", DescribeLive(c, RatesBetween(c, nullptr)).c_str());
    return 0;
  }
  // The receiver may not have written its first file yet: wait up to 10 s.
  std::optional<LiveCounters> last;
  for (int tries = 0; !last; ++tries) {
    auto c = ReadLiveCounters(path);
    if (c.ok()) {
      last = *c;
    } else if (c.status().code() != StatusCode::kNotFound || tries >= 100) {
      return c.status();
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
  if (last->final) {  // the receiver has ended: its totals, over its run
    std::printf("%s\n", DescribeLive(*last, RatesBetween(*last, nullptr)).c_str());
    return 0;
  }
  int64_t printed = 0;
  while (!last->final && (lines == 0 || printed < lines)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    MIMIC_ASSIGN_OR_RETURN(LiveCounters c, ReadLiveCounters(path));
    // A line per rewrite (about a second apart); the last read's totals
    // when the receiver has ended.
    if (c.seconds - last->seconds < 0.5 && !c.final) continue;
    std::printf("%s\n", DescribeLive(c, RatesBetween(c, &*last)).c_str());
    std::fflush(stdout);
    ++printed;
    last = c;
  }
  return 0;
}

}  // namespace

std::string BitrateReportToJson(const std::string& input, const MotorCodecConfig& config,
                                const BitrateReport& r,
                                const std::vector<AlternativeRow>& alternatives,
                                const std::optional<H264Reference>& h264,
                                const std::optional<double>& jitter_floor,
                                const ActivationFilterOptions& filter, const SmoothingReport& sm) {
  Json j;
  j["input"] = input;
  j["frames_per_bundle"] = config.frames_per_bundle;
  j["intra_period_frames"] = config.intra_period_frames;
  j["quantiser"] = config.levels == kPerceptualLevels ? "perceptual" : "uniform";
  j["default_levels"] = config.levels[0];
  j["duration_s"] = Num(r.duration_s);
  j["mean_capture_interval_ms"] = Num(r.mean_capture_interval_ms);
  j["frames"] = r.frames;
  j["bundles"] = r.bundles;
  j["payload_bytes"] = r.payload_bytes;
  j["payload_kbps"] = Num(r.payload_kbps);
  j["packets_per_s"] = Num(r.packets_per_s);
  j["wire_kbps_ipv4"] = Num(r.wire_kbps_ipv4);
  j["wire_kbps_ipv6"] = Num(r.wire_kbps_ipv6);
  j["sealed_wire_kbps_ipv4"] = Num(r.sealed_wire_kbps_ipv4);
  j["sealed_wire_kbps_ipv6"] = Num(r.sealed_wire_kbps_ipv6);
  j["keepalive_kbps_ipv4"] = Num(r.keepalive_kbps_ipv4);
  j["keepalive_kbps_ipv6"] = Num(r.keepalive_kbps_ipv6);
  Json framing = Json::object();
  for (int i = 0; i < kNumFramingParts; ++i) {
    framing[kFramingPartNames[i]] = Num(r.framing_bytes_per_packet[i]);
  }
  j["framing_bytes_per_packet"] = framing;
  j["sealing_bytes_per_packet"] = Num(r.sealing_bytes_per_packet);
  j["bits_per_frame"] = Num(r.bits_per_frame);
  j["intra_frames"] = r.intra_frames;
  j["intra_bit_share"] = Num(r.intra_bit_share);
  j["time_bits_per_frame"] = Num(r.time_bits_per_frame);
  j["moves_per_frame"] = Num(r.moves_per_frame);
  j["bits_per_move"] = Num(r.bits_per_move);
  j["hold_floor_moves_per_frame"] = Num(r.hold_floor_moves_per_frame);
  j["level_floor_moves_per_frame"] = Num(r.level_floor_moves_per_frame);
  j["linear_floor_moves_per_frame"] = Num(r.linear_floor_moves_per_frame);
  j["ramp_floor_moves_per_frame"] = Num(r.ramp_floor_moves_per_frame);
  j["bundle_ramp_floor_moves_per_frame"] = Num(r.bundle_ramp_floor_moves_per_frame);
  j["level_ramp_floor_moves_per_frame"] = Num(r.level_ramp_floor_moves_per_frame);
  j["ramp_model_hold_moves_per_frame"] = Num(r.ramp_model.hold_moves_per_frame);
  j["ramp_model_ramp_moves_per_frame"] = Num(r.ramp_model.ramp_moves_per_frame);
  j["ramp_model_flag_bits_per_move"] = Num(r.ramp_model.ramp_flag_bits_per_move);
  j["ramp_model_always_ramp_moves_per_frame"] = Num(r.ramp_model.always_ramp_moves_per_frame);
  j["surface_budget_mm"] = config.surface ? Num(config.surface->bound_mm) : 0.0;
  j["exact_checks"] = r.exact_checks;
  j["bound_misses"] = r.bound_misses;
  j["max_abs_error"] = Num(r.max_abs_error);
  j["max_abs_error_control"] = std::string(Info(r.max_abs_error_control).name);
  j["rms_error"] = Num(r.rms_error);
  j["bit_exact"] = r.bit_exact;
  if (r.surface_measured) {
    j["max_vertex_error_mm"] = Num(r.max_vertex_error_mm);
    j["max_vertex_error_frame"] = r.max_vertex_error_frame;
    j["max_lid_error_mm"] = Num(r.max_lid_error_mm);
  }
  if (jitter_floor) j["jitter_entropy_floor_kbps"] = Num(*jitter_floor);
  j["smoothing"] = {{"strength", Num(filter.strength)},
                    {"filter", filter.kind == FilterKind::kOneEuro ? "one-euro" : "kalman"},
                    {"still_samples", sm.still_samples},
                    {"raw_still_jitter", Num(sm.raw_still_jitter)},
                    {"smoothed_still_jitter", Num(sm.smoothed_still_jitter)},
                    {"still_jitter_ratio", Num(sm.still_jitter_ratio)},
                    {"jaw_lag_ms", Num(sm.jaw_lag_ms)},
                    {"lid_left_lag_ms", Num(sm.lid_left_lag_ms)},
                    {"lid_right_lag_ms", Num(sm.lid_right_lag_ms)},
                    {"added_lag_ms", Num(sm.added_lag_ms)},
                    {"smile_lag_ms", Num(sm.smile_lag_ms)}};
  Json controls = Json::object();
  for (int c = 0; c < kNumControls; ++c) {
    controls[std::string(Info(c).name)] = {{"bits_per_frame", Num(r.bits_per_frame_per_control[c])},
                                           {"max_abs_error", Num(r.max_abs_error_per_control[c])},
                                           {"lag_ms", Num(sm.lag_ms[c])}};
  }
  j["controls"] = controls;
  Json alt = Json::array();
  for (const AlternativeRow& a : alternatives) {
    alt.push_back({{"name", a.name},
                   {"payload_kbps", Num(a.payload_kbps)},
                   {"bits_per_frame", Num(a.bits_per_frame)}});
  }
  j["alternatives"] = alt;
  if (h264) {
    j["h264"] = {{"video", h264->video},
                 {"crf", h264->crf},
                 {"preset", h264->preset},
                 {"duration_s", Num(h264->duration_s)},
                 {"kbps", Num(h264->kbps)},
                 {"ratio_to_wire_ipv4", Num(h264->kbps / std::max(r.wire_kbps_ipv4, 1e-9))},
                 {"ratio_to_payload", Num(h264->kbps / std::max(r.payload_kbps, 1e-9))}};
  }
  Json series = Json::array();
  for (size_t i = 0; i < r.window_time_s.size(); ++i) {
    series.push_back(
        {Num(r.window_time_s[i]), Num(r.window_payload_kbps[i]), Num(r.window_wire_kbps_ipv4[i])});
  }
  j["per_second_time_payload_wire_ipv4_kbps"] = series;
  return j.dump(2) + "\n";
}

StatusOr<int> RunBitrateTool(const BitrateToolOptions& o) {
  if (!o.video.empty()) {
    return InvalidArgument(
        "--video: not yet: needs the sender pipeline (tracker and mapper); use --recording or "
        "--synthetic");
  }
  if (!o.counters.empty()) return FollowCounters(o.counters, o.follow, o.follow_lines);
  if (o.follow) return InvalidArgument("--follow needs --counters FILE");
  if (o.synthetic == !o.recording.empty()) {
    return InvalidArgument("give exactly one of --recording FILE and --synthetic");
  }
  MotorCodecConfig config;
  config.frames_per_bundle = static_cast<int>(o.frames_per_bundle);
  config.intra_period_frames = static_cast<int>(o.intra_period);
  if (o.levels < kMinLevels || o.levels > kMaxLevels) {
    return InvalidArgument("--levels must be in [" + std::to_string(kMinLevels) + ", " +
                           std::to_string(kMaxLevels) + "]");
  }
  config.levels.fill(static_cast<uint16_t>(o.levels));
  if (o.quantiser == "perceptual") {
    if (o.levels_given) return InvalidArgument("--levels needs --quantiser uniform");
    config.UsePerceptualSteps();
    for (int c = 0; c < kNumControls; ++c) {
      const double gain = kPerceptualGainMm[c];
      const double range = Info(c).max - Info(c).min;
      if (gain > 0 && o.step_mm > 0) {
        config.levels[c] = static_cast<uint16_t>(std::clamp(
            static_cast<int>(std::ceil(range * gain / o.step_mm)), kMinLevels, kMaxLevels));
      }
      if (gain > 0 && o.dead_zone_mm >= 0) {
        config.dead_zone[c] = static_cast<float>(o.dead_zone_mm / gain);
      }
      if (gain == 0 && o.pose_levels > 0) config.levels[c] = static_cast<uint16_t>(o.pose_levels);
      if (gain == 0 && o.pose_dead_zone >= 0) {
        config.dead_zone[c] = static_cast<float>(o.pose_dead_zone * range);
      }
    }
    if (!(o.bound_mm > 0 && o.bound_mm <= 10))
      return InvalidArgument("--bound-mm must be in (0, 10]");
    if (o.surface_budget) config.surface = MakeSurfaceBudget(o.bound_mm, o.exact_check);
  } else if (o.quantiser != "uniform") {
    return InvalidArgument("--quantiser must be perceptual or uniform");
  }
  if (o.predictor == "previous") {
    config.predictor = Predictor::kPrevious;
  } else if (o.predictor == "linear") {
    config.predictor = Predictor::kLinear;
  } else if (o.predictor == "none") {
    config.predictor = Predictor::kNone;
  } else {
    return InvalidArgument("--predictor must be previous, linear or none");
  }

  MotorRecording recording;
  std::string input;
  std::optional<double> jitter_floor;
  if (o.synthetic) {
    if (!(o.duration > 0 && o.duration <= 3600))
      return InvalidArgument("--duration must be in (0, 3600]");
    if (!(o.jitter_correlation >= 0 && o.jitter_correlation < 1)) {
      return InvalidArgument("--jitter-correlation must be in [0, 1)");
    }
    PerformanceOptions options;
    options.seed = static_cast<uint64_t>(o.seed);
    options.duration_s = o.duration;
    options.jitter_correlation = o.jitter_correlation;
    if (!(o.jitter_sigma >= 0 && o.jitter_sigma <= 0.2)) {
      return InvalidArgument("--jitter-sigma must be in [0, 0.2]");
    }
    options.jitter_sigma = o.jitter_sigma;
    recording = GeneratePerformance(options);
    if (o.jitter_correlation == 0) {  // the floor assumes jitter independent per frame
      PerformanceOptions clean = options;
      clean.jitter_sigma = 0;
      jitter_floor = JitterEntropyFloorKbps(GeneratePerformance(clean), o.jitter_sigma, config);
    }
    input = "synthetic seed " + std::to_string(o.seed);
  } else {
    MIMIC_ASSIGN_OR_RETURN(recording, ReadMotorRecording(o.recording));
    input = o.recording;
  }
  if (recording.frames.empty()) return InvalidArgument("the input has no frames");
  config.frame_interval_us = static_cast<uint32_t>(std::lround(1e9 / recording.frame_rate_millihz));
  MIMIC_RETURN_IF_ERROR(ValidateConfig(config));
  if (!o.save_recording.empty())
    MIMIC_RETURN_IF_ERROR(WriteMotorRecording(o.save_recording, recording));

  ActivationFilterOptions filter;
  filter.strength = o.smoothing;
  if (o.filter == "one-euro") {
    filter.kind = FilterKind::kOneEuro;
  } else if (o.filter == "kalman") {
    filter.kind = FilterKind::kKalman;
  } else {
    return InvalidArgument("--filter must be one-euro or kalman");
  }
  MIMIC_RETURN_IF_ERROR(ValidateFilterOptions(filter));
  const MotorRecording raw = recording;
  recording = SmoothRecording(raw, filter);
  const SmoothingReport sm = MeasureSmoothing(raw, recording);

  MIMIC_ASSIGN_OR_RETURN(BitrateReport r, MeasureBitrate(recording, config, o.progress, o.surface));
  r.hold_floor_moves_per_frame = HoldFloorMovesPerFrame(recording, o.bound_mm);
  r.level_floor_moves_per_frame = LevelHoldFloorMovesPerFrame(recording, o.bound_mm, config.levels);
  r.linear_floor_moves_per_frame = LinearHoldFloorMovesPerFrame(recording, o.bound_mm);
  r.ramp_floor_moves_per_frame = RampHoldFloorMovesPerFrame(recording, o.bound_mm, 0);
  r.bundle_ramp_floor_moves_per_frame =
      RampHoldFloorMovesPerFrame(recording, o.bound_mm, config.frames_per_bundle);
  r.level_ramp_floor_moves_per_frame =
      RampHoldFloorMovesPerFrame(recording, o.bound_mm, config.frames_per_bundle, &config.levels);
  r.ramp_model = ModelRampPredictor(recording, o.bound_mm, config.levels,
                                    std::max(1, config.frames_per_bundle - 1));
  std::optional<VoiceCallReport> call;
  if (!o.audio.empty()) {
    const std::optional<AudioMode> mode = ParseAudioMode(o.audio_mode);
    if (!mode || *mode == AudioMode::kNone)
      return InvalidArgument("--audio-mode must be one of " + AudioModeList());
    if (o.audio_packet_ms < 20 || o.audio_packet_ms > 1000)
      return InvalidArgument("--audio-packet-ms must be 20..1000");
    MIMIC_ASSIGN_OR_RETURN(PcmAudio speech, ReadWav(o.audio));
    MIMIC_ASSIGN_OR_RETURN(call, MeasureVoiceCall(recording, config, speech,
                                                  {.mode = *mode,
                                                   .opus_bps = static_cast<int>(o.opus_bps),
                                                   .audio_packet_us = o.audio_packet_ms * 1000}));
  }
  std::optional<AppearanceCost> appearance;
  if (!o.appearance_profile.empty()) {
    MIMIC_ASSIGN_OR_RETURN(const profile::Profile p, LoadProfile(o.appearance_profile));
    if (!p.has_appearance()) {
      return UnusableInput("--profile " + o.appearance_profile +
                           " holds no appearance (it was calibrated with --no-appearance, or "
                           "without the landmark teacher)");
    }
    MIMIC_ASSIGN_OR_RETURN(const Appearance a, FromProto(p.appearance()));
    const std::string bytes = SerializeAppearance(a);
    MIMIC_ASSIGN_OR_RETURN(
        appearance,
        MeasureAppearanceCost(std::vector<uint8_t>(bytes.begin(), bytes.end()), a.jpeg.size()));
  }
  std::vector<AlternativeRow> alt;
  if (o.alternatives) alt = MeasureAlternatives(recording, config);
  std::optional<H264Reference> h264;
  if (!o.h264_video.empty()) {
    MIMIC_ASSIGN_OR_RETURN(h264, EncodeH264Reference(o.h264_video, static_cast<int>(o.crf)));
  }

  std::printf(
      "input            %s: %lld frames, %.1f s at %.3f fps; capture times %.1f ms apart on "
      "average\n",
      input.c_str(), static_cast<long long>(r.frames), r.duration_s,
      recording.frame_rate_millihz / 1000.0, r.mean_capture_interval_ms);
  std::printf(
      "codec            %d frames/bundle, intra every <= %d frames, %s quantiser, %s prediction\n",
      config.frames_per_bundle, config.intra_period_frames,
      o.quantiser == "perceptual" ? "perceptual" : (std::to_string(o.levels) + "-level").c_str(),
      o.predictor.c_str());
  std::printf(
      "smoothing        %s %.2f: still jitter %.5f -> %.5f of range (ratio %.3f, %lld "
      "samples); lag jaw %.1f ms, lids %.1f / %.1f ms, smile %.1f ms\n",
      o.filter.c_str(), o.smoothing, sm.raw_still_jitter, sm.smoothed_still_jitter,
      sm.still_jitter_ratio, static_cast<long long>(sm.still_samples), sm.jaw_lag_ms,
      sm.lid_left_lag_ms, sm.lid_right_lag_ms, sm.smile_lag_ms);
  std::printf("payload          %.3f kbit/s  (%.1f bits/frame, %lld bytes)\n", r.payload_kbps,
              r.bits_per_frame, static_cast<long long>(r.payload_bytes));
  if (jitter_floor) {
    std::printf(
        "jitter floor     %.3f kbit/s: entropy of the quantised jitter alone "
        "(sigma %.4g, white)\n",
        *jitter_floor, o.jitter_sigma);
  }
  std::printf("packets          %.2f /s\n", r.packets_per_s);
  std::printf("wire IPv4        %.3f kbit/s   with --key %.3f kbit/s\n", r.wire_kbps_ipv4,
              r.sealed_wire_kbps_ipv4);
  std::printf("wire IPv6        %.3f kbit/s   with --key %.3f kbit/s\n", r.wire_kbps_ipv6,
              r.sealed_wire_kbps_ipv6);
  std::printf("keepalives       %.3f kbit/s IPv4, %.3f kbit/s IPv6 (not included above)\n",
              r.keepalive_kbps_ipv4, r.keepalive_kbps_ipv6);
  double framing = 0;
  for (double b : r.framing_bytes_per_packet) framing += b;
  std::printf("framing          %.2f bytes a packet besides the payload (+28 IPv4/UDP):", framing);
  for (int i = 0; i < kNumFramingParts; ++i) {
    std::printf("%s%s %.2f", i % 4 ? ", " : "\n  ", kFramingPartNames[i],
                r.framing_bytes_per_packet[i]);
  }
  std::printf(
      "\n  --key adds %.2f bytes a packet (sequence, sealed kind byte, 16-byte tag; no id)\n",
      r.sealing_bytes_per_packet);
  std::printf("intra            %lld frames, %.1f %% of the bits\n",
              static_cast<long long>(r.intra_frames), 100 * r.intra_bit_share);
  std::printf(
      "moves            %.2f a frame at %.2f bits (hold floor %.2f a frame: each control alone "
      "within %.2f mm, knowing the recording; %.2f on the codec's levels); time deviations "
      "%.2f bits/frame\n",
      r.moves_per_frame, r.bits_per_move, r.hold_floor_moves_per_frame, o.bound_mm,
      r.level_floor_moves_per_frame, r.time_bits_per_frame);
  std::printf(
      "ramp floors      %.2f moves a frame holding or ramping, a value a move (%.2f with ramps "
      "within %d-frame bundles, %.2f moving to the codec's levels); %.2f lines, a value and a "
      "slope a move\n",
      r.ramp_floor_moves_per_frame, r.bundle_ramp_floor_moves_per_frame, config.frames_per_bundle,
      r.level_ramp_floor_moves_per_frame, r.linear_floor_moves_per_frame);
  std::printf(
      "ramp model       causal, each control alone, %d frames ahead: %.2f moves a frame "
      "continuing ramps plus %.2f bits a move choosing them (%.2f always ramping), against "
      "%.2f holding\n",
      std::max(1, config.frames_per_bundle - 1), r.ramp_model.ramp_moves_per_frame,
      r.ramp_model.ramp_flag_bits_per_move, r.ramp_model.always_ramp_moves_per_frame,
      r.ramp_model.hold_moves_per_frame);
  if (config.surface) {
    std::printf(
        "surface budget   %.4f mm jointly on the linear form (--bound-mm %.3f less its margin); "
        "%lld exact checks; %lld frames the encoder could not bring within it\n",
        config.surface->bound_mm, o.bound_mm, static_cast<long long>(r.exact_checks),
        static_cast<long long>(r.bound_misses));
  }
  std::printf("error            max %.6f of range (%s), rms %.6f; 1/256 = %.6f\n", r.max_abs_error,
              std::string(Info(r.max_abs_error_control).name).c_str(), r.rms_error, 1.0 / 256);
  std::printf("bit-exact        %s\n", r.bit_exact ? "yes" : "NO");
  if (r.surface_measured) {
    std::printf("surface error    max %.4f mm (frame %lld), eyelids %.4f mm; bound 0.25 mm\n",
                r.max_vertex_error_mm, static_cast<long long>(r.max_vertex_error_frame),
                r.max_lid_error_mm);
  }
  std::printf("bits/frame by control:");
  for (int c = 0; c < kNumControls; ++c) {
    std::printf("%s%.*s %.2f", c % 4 ? ", " : "\n  ", static_cast<int>(Info(c).name.size()),
                Info(c).name.data(), r.bits_per_frame_per_control[c]);
  }
  std::printf("\n");
  if (!alt.empty()) {
    std::printf("alternatives (same quantised values):\n");
    for (const auto& a : alt) {
      std::printf("  %-84s %8.3f kbit/s %7.1f bits/frame\n", a.name.c_str(), a.payload_kbps,
                  a.bits_per_frame);
    }
  }
  if (h264) {
    std::printf(
        "H.264            %s: %.1f kbit/s (libx264 crf %d, preset %s); %.0fx the IPv4 wire "
        "rate\n",
        h264->video.c_str(), h264->kbps, h264->crf, h264->preset.c_str(),
        h264->kbps / std::max(r.wire_kbps_ipv4, 1e-9));
    if (o.synthetic || !o.recording.empty()) {
      std::printf(
          "                 (the activation figures are from %s, not from this video: "
          "video input needs the sender pipeline)\n",
          input.c_str());
    }
  }
  if (call) {
    std::printf(
        "voice call       %s speech, %lld ms audio packets: %.2f datagrams/s, %.0f %% with both\n"
        "  face %.3f + voice %.3f + framing %.3f = wire IPv4 %.3f kbit/s\n"
        "  wire IPv6 %.3f kbit/s (framing %.3f); with --key IPv4 %.3f kbit/s (framing %.3f)\n",
        AudioModeName(call->mode), static_cast<long long>(o.audio_packet_ms), call->packets_per_s,
        100 * call->shared_fraction, call->face_kbps, call->voice_kbps, call->framing_kbps_ipv4,
        call->wire_kbps_ipv4, call->wire_kbps_ipv6, call->framing_kbps_ipv6,
        call->sealed_wire_kbps_ipv4, call->sealed_framing_kbps_ipv4);
    for (const auto* p : {&call->parts, &call->sealed_parts}) {
      std::printf(
          "  %s bytes a datagram: kind %.2f, %s %.2f, tag %.2f, time %.2f, face header %.2f, "
          "audio header %.2f, repeated bundles %.2f (+28 IPv4/UDP)\n",
          p == &call->parts ? "framing" : "--key  ", p->kind,
          p == &call->parts ? "session id" : "sequence", p->session, p->seal_tag, p->time,
          p->face_header, p->audio_header, p->redundant_payload);
    }
  }
  if (appearance) {
    std::printf(
        "appearance       %llu bytes once (a %llu-byte JPEG), not in the rates above: %llu "
        "datagrams, %llu B on the wire IPv4 (%llu with --key); +%llu B a Hello\n",
        static_cast<unsigned long long>(appearance->payload_bytes),
        static_cast<unsigned long long>(appearance->jpeg_bytes),
        static_cast<unsigned long long>(appearance->datagrams),
        static_cast<unsigned long long>(appearance->wire_bytes_ipv4),
        static_cast<unsigned long long>(appearance->sealed_wire_bytes_ipv4),
        static_cast<unsigned long long>(appearance->hello_offer_bytes));
  }
  if (!r.bit_exact) return Internal("decoder output differs from the encoder's reconstruction");
  if (!o.json.empty()) {
    std::string json = BitrateReportToJson(input, config, r, alt, h264, jitter_floor, filter, sm);
    if (call) {
      nlohmann::ordered_json j = nlohmann::ordered_json::parse(json);
      j["voice_call"] = {{"mode", AudioModeName(call->mode)},
                         {"audio_packet_ms", o.audio_packet_ms},
                         {"packets_per_s", call->packets_per_s},
                         {"shared_fraction", call->shared_fraction},
                         {"face_kbps", call->face_kbps},
                         {"voice_kbps", call->voice_kbps},
                         {"framing_kbps_ipv4", call->framing_kbps_ipv4},
                         {"wire_kbps_ipv4", call->wire_kbps_ipv4},
                         {"framing_kbps_ipv6", call->framing_kbps_ipv6},
                         {"wire_kbps_ipv6", call->wire_kbps_ipv6},
                         {"sealed_framing_kbps_ipv4", call->sealed_framing_kbps_ipv4},
                         {"sealed_wire_kbps_ipv4", call->sealed_wire_kbps_ipv4}};
      for (const auto* p : {&call->parts, &call->sealed_parts}) {
        j["voice_call"][p == &call->parts ? "framing_bytes_per_datagram"
                                          : "sealed_framing_bytes_per_datagram"] = {
            {"kind", p->kind},
            {"session", p->session},
            {"seal_tag", p->seal_tag},
            {"time", p->time},
            {"face_header", p->face_header},
            {"audio_header", p->audio_header},
            {"redundant_payload", p->redundant_payload}};
      }
      json = j.dump(2) + "\n";
    }
    if (appearance) {
      nlohmann::ordered_json j = nlohmann::ordered_json::parse(json);
      j["appearance"] = {{"payload_bytes", appearance->payload_bytes},
                         {"jpeg_bytes", appearance->jpeg_bytes},
                         {"datagrams", appearance->datagrams},
                         {"datagram_bytes", appearance->datagram_bytes},
                         {"sealed_datagram_bytes", appearance->sealed_datagram_bytes},
                         {"wire_bytes_ipv4", appearance->wire_bytes_ipv4},
                         {"sealed_wire_bytes_ipv4", appearance->sealed_wire_bytes_ipv4},
                         {"hello_offer_bytes", appearance->hello_offer_bytes}};
      json = j.dump(2) + "\n";
    }
    MIMIC_RETURN_IF_ERROR(WriteFileAtomic(o.json, json));
  }
  if (!o.plot.empty()) {
    Series payload{"payload", r.window_time_s, r.window_payload_kbps, std::nullopt};
    Series wire{"wire IPv4", r.window_time_s, r.window_wire_kbps_ipv4, std::nullopt};
    ChartOptions options;
    options.title = "mimic-bitrate: " + input;
    options.x_label = "time (s)";
    options.y_label = "kbit/s";
    options.y_min = 0;
    MIMIC_RETURN_IF_ERROR(WritePng(o.plot, DrawLineChart({payload, wire}, options)));
  }
  return kExitOk;
}

}  // namespace mimic
