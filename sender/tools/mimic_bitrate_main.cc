// mimic-bitrate: what the activation stream costs. Runs the motor codec
// over a recording (or the scripted performance) and reports payload and
// wire bitrates, bits per frame and per control, the intra share and the
// reconstruction error; optionally the H.264 bitrate of a video for
// comparison. Writes JSON and a PNG plot of bitrate over time. With
// --counters FILE it reads a running receiver's stats file instead.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>

#include "common/base/file.h"
#include "common/base/flags.h"
#include "common/codec/motor_codec.h"
#include "common/codec/motor_recording.h"
#include "sender/bitrate/bitrate_report.h"
#include "sender/bitrate/h264_reference.h"
#include "sender/bitrate/live_counters.h"
#include "sender/bitrate/scripted_performance.h"
#include "sender/bitrate/smoothing_report.h"
#include "sender/viz/line_chart.h"

namespace mimic {
namespace {

std::string JsonNumber(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6g", std::isfinite(v) ? v : 0.0);
  return buf;
}

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (static_cast<unsigned char>(ch) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\u%04x", ch);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

std::string ReportJson(const std::string& input, const MotorCodecConfig& config,
                       const BitrateReport& r, const std::vector<AlternativeRow>& alternatives,
                       const std::optional<H264Reference>& h264,
                       const std::optional<double>& jitter_floor,
                       const ActivationFilterOptions& filter, const SmoothingReport& sm) {
  std::string j = "{\n";
  auto field = [&](const std::string& name, const std::string& value, bool last = false) {
    j += "  " + JsonString(name) + ": " + value + (last ? "\n" : ",\n");
  };
  field("input", JsonString(input));
  field("frames_per_bundle", std::to_string(config.frames_per_bundle));
  field("intra_period_frames", std::to_string(config.intra_period_frames));
  field("quantiser", JsonString(config.levels == kPerceptualLevels ? "perceptual" : "uniform"));
  field("default_levels", std::to_string(config.levels[0]));
  field("duration_s", JsonNumber(r.duration_s));
  field("frames", std::to_string(r.frames));
  field("bundles", std::to_string(r.bundles));
  field("payload_bytes", std::to_string(r.payload_bytes));
  field("payload_kbps", JsonNumber(r.payload_kbps));
  field("packets_per_s", JsonNumber(r.packets_per_s));
  field("wire_kbps_ipv4", JsonNumber(r.wire_kbps_ipv4));
  field("wire_kbps_ipv6", JsonNumber(r.wire_kbps_ipv6));
  field("sealed_wire_kbps_ipv4", JsonNumber(r.sealed_wire_kbps_ipv4));
  field("sealed_wire_kbps_ipv6", JsonNumber(r.sealed_wire_kbps_ipv6));
  field("keepalive_kbps_ipv4", JsonNumber(r.keepalive_kbps_ipv4));
  field("keepalive_kbps_ipv6", JsonNumber(r.keepalive_kbps_ipv6));
  std::string framing = "{";
  for (int i = 0; i < kNumFramingParts; ++i) {
    framing += std::string(i ? ", " : "") + JsonString(kFramingPartNames[i]) + ": " +
               JsonNumber(r.framing_bytes_per_packet[i]);
  }
  field("framing_bytes_per_packet", framing + "}");
  field("sealing_bytes_per_packet", JsonNumber(r.sealing_bytes_per_packet));
  field("bits_per_frame", JsonNumber(r.bits_per_frame));
  field("intra_frames", std::to_string(r.intra_frames));
  field("intra_bit_share", JsonNumber(r.intra_bit_share));
  field("max_abs_error", JsonNumber(r.max_abs_error));
  field("max_abs_error_control", JsonString(std::string(Info(r.max_abs_error_control).name)));
  field("rms_error", JsonNumber(r.rms_error));
  field("bit_exact", r.bit_exact ? "true" : "false");
  if (r.surface_measured) {
    field("max_vertex_error_mm", JsonNumber(r.max_vertex_error_mm));
    field("max_vertex_error_frame", std::to_string(r.max_vertex_error_frame));
    field("max_lid_error_mm", JsonNumber(r.max_lid_error_mm));
  }
  if (jitter_floor) field("jitter_entropy_floor_kbps", JsonNumber(*jitter_floor));
  field("smoothing",
        "{\"strength\": " + JsonNumber(filter.strength) + ", \"filter\": " +
            JsonString(filter.kind == FilterKind::kOneEuro ? "one-euro" : "kalman") +
            ", \"still_samples\": " + std::to_string(sm.still_samples) +
            ", \"raw_still_jitter\": " + JsonNumber(sm.raw_still_jitter) +
            ", \"smoothed_still_jitter\": " + JsonNumber(sm.smoothed_still_jitter) +
            ", \"still_jitter_ratio\": " + JsonNumber(sm.still_jitter_ratio) +
            ", \"jaw_lag_ms\": " + JsonNumber(sm.jaw_lag_ms) +
            ", \"lid_left_lag_ms\": " + JsonNumber(sm.lid_left_lag_ms) +
            ", \"lid_right_lag_ms\": " + JsonNumber(sm.lid_right_lag_ms) +
            ", \"added_lag_ms\": " + JsonNumber(sm.added_lag_ms) + "}");
  std::string per = "{";
  for (int c = 0; c < kNumControls; ++c) {
    per += (c ? ", " : "") + JsonString(std::string(Info(c).name)) +
           ": {\"bits_per_frame\": " + JsonNumber(r.bits_per_frame_per_control[c]) +
           ", \"max_abs_error\": " + JsonNumber(r.max_abs_error_per_control[c]) + "}";
  }
  field("controls", per + "}");
  std::string alt = "[";
  for (size_t i = 0; i < alternatives.size(); ++i) {
    alt += std::string(i ? ", " : "") + "{\"name\": " + JsonString(alternatives[i].name) +
           ", \"payload_kbps\": " + JsonNumber(alternatives[i].payload_kbps) +
           ", \"bits_per_frame\": " + JsonNumber(alternatives[i].bits_per_frame) + "}";
  }
  field("alternatives", alt + "]");
  if (h264) {
    field("h264",
          "{\"video\": " + JsonString(h264->video) + ", \"crf\": " + std::to_string(h264->crf) +
              ", \"preset\": " + JsonString(h264->preset) +
              ", \"duration_s\": " + JsonNumber(h264->duration_s) +
              ", \"kbps\": " + JsonNumber(h264->kbps) + ", \"ratio_to_wire_ipv4\": " +
              JsonNumber(h264->kbps / std::max(r.wire_kbps_ipv4, 1e-9)) +
              ", \"ratio_to_payload\": " + JsonNumber(h264->kbps / std::max(r.payload_kbps, 1e-9)) +
              "}");
  }
  std::string series = "[";
  for (size_t i = 0; i < r.window_time_s.size(); ++i) {
    series += std::string(i ? ", " : "") + "[" + JsonNumber(r.window_time_s[i]) + ", " +
              JsonNumber(r.window_payload_kbps[i]) + ", " + JsonNumber(r.window_wire_kbps_ipv4[i]) +
              "]";
  }
  field("per_second_time_payload_wire_ipv4_kbps", series + "]", true);
  return j + "}\n";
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
}  // namespace mimic

int main(int argc, char** argv) {
  using namespace mimic;
  std::string recording_path, video, h264_video, json_path, plot_path, save_recording, counters;
  std::string predictor = "previous", filter_name = "one-euro", quantiser = "perceptual";
  double smoothing = kDefaultSmoothing;
  double step_mm = 0, dead_zone_mm = -1, pose_dead_zone = -1;
  int64_t pose_levels = 0;
  bool synthetic = false, alternatives = false, progress = true, follow = false;
  bool surface = true;
  int64_t follow_lines = 0;
  int64_t frames_per_bundle = 10, intra_period = 30, levels = kDefaultLevels, seed = 1;
  int64_t crf = 23;
  double duration = 60, jitter_correlation = 0, jitter_sigma = 0.01;
  Flags flags("mimic-bitrate", "(--recording FILE | --synthetic) [options]",
              "Runs Mimic's motor codec over an activation recording or the scripted\n"
              "performance and reports payload kbit/s, packets/s, wire kbit/s for IPv4\n"
              "and IPv6 (28/48 bytes of headers a packet, real protobuf FramePacket\n"
              "framing; also with --key sealing: +16 byte tag and Sealed framing), bits\n"
              "per frame and per control, the intra-frame share and the reconstruction\n"
              "error. With --h264 VIDEO it also encodes VIDEO with libx264 (ffmpeg) at\n"
              "--crf and reports that bitrate and the ratio.");
  flags.AddString("recording", &recording_path, "a motor recording (.mimicrec) to encode", "FILE");
  flags.AddBool("synthetic", &synthetic, "encode the scripted performance instead");
  flags.AddString("video", &video, "a video through the sender pipeline (not yet available)",
                  "FILE");
  flags.AddInt("seed", &seed, "scripted performance: random seed");
  flags.AddDouble("duration", &duration, "scripted performance: length in seconds", "S");
  flags.AddDouble("jitter-sigma", &jitter_sigma,
                  "scripted performance: tracker jitter deviation, in units of a control's range");
  flags.AddDouble("jitter-correlation", &jitter_correlation,
                  "scripted performance: frame-to-frame correlation of the tracker jitter");
  flags.AddString("save-recording", &save_recording, "also write the input as a recording", "FILE");
  flags.AddInt("frames-per-bundle", &frames_per_bundle,
               "frames a packet (10 low-bitrate, 1 low-latency)");
  flags.AddInt("intra-period", &intra_period, "intra frames at most this many frames apart");
  flags.AddString("quantiser", &quantiser,
                  "perceptual (the face model's steps and dead zones, as mimic-send) or uniform "
                  "(--levels steps across every control's range, no dead zone)",
                  "NAME");
  flags.AddInt("levels", &levels, "--quantiser uniform: steps across every control's range");
  flags.AddDouble("step-mm", &step_mm,
                  "perceptual: measure other steps, mm of surface a step (the table is then "
                  "sent with each intra bundle; 0 = the committed table's)",
                  "MM");
  flags.AddDouble("dead-zone-mm", &dead_zone_mm, "perceptual: measure another dead zone, mm",
                  "MM");
  flags.AddInt("pose-levels", &pose_levels, "perceptual: measure other steps for head pose (0 = 128)");
  flags.AddDouble("pose-dead-zone", &pose_dead_zone,
                  "perceptual: measure a head-pose dead zone, fraction of each range", "F");
  flags.AddString("predictor", &predictor, "previous, linear or none", "NAME");
  flags.AddDouble("smoothing", &smoothing,
                  "smooth the activations first, as mimic-send --smoothing does (0 = off .. 1); "
                  "errors are then measured against the smoothed activations",
                  "S");
  flags.AddString("filter", &filter_name, "the smoothing filter: one-euro or kalman", "NAME");
  flags.AddBool("surface-error", &surface,
                "measure the error on the face model's surface, mm (two static solves a frame)");
  flags.AddBool("alternatives", &alternatives,
                "also measure alternative codings of the same values");
  flags.AddString("json", &json_path, "write the report as JSON", "FILE");
  flags.AddString("plot", &plot_path, "write a PNG plot of bitrate over time", "FILE");
  flags.AddString("h264", &h264_video, "encode this video with libx264 for comparison", "VIDEO");
  flags.AddInt("crf", &crf, "libx264 constant rate factor for --h264");
  flags.AddString("counters", &counters,
                  "report a running receiver's counters and bitrate from its stats file "
                  "(mimic-recv --stats-json FILE)",
                  "FILE");
  flags.AddBool("follow", &follow, "with --counters: a line a second until the receiver ends");
  flags.AddInt("lines", &follow_lines, "with --follow: stop after this many lines (0 = no limit)");
  flags.AddBool("progress", &progress, "show a progress bar");
  return RunMain(flags, argc, argv, [&]() -> StatusOr<int> {
    if (!video.empty()) {
      return InvalidArgument(
          "--video: not yet: needs the sender pipeline (tracker and mapper); use --recording or "
          "--synthetic");
    }
    if (!counters.empty()) return FollowCounters(counters, follow, follow_lines);
    if (follow) return InvalidArgument("--follow needs --counters FILE");
    if (synthetic == !recording_path.empty()) {
      return InvalidArgument("give exactly one of --recording FILE and --synthetic");
    }
    MotorCodecConfig config;
    config.frames_per_bundle = static_cast<int>(frames_per_bundle);
    config.intra_period_frames = static_cast<int>(intra_period);
    if (levels < kMinLevels || levels > kMaxLevels) {
      return InvalidArgument("--levels must be in [" + std::to_string(kMinLevels) + ", " +
                             std::to_string(kMaxLevels) + "]");
    }
    config.levels.fill(static_cast<uint16_t>(levels));
    if (quantiser == "perceptual") {
      if (flags.Given("levels")) return InvalidArgument("--levels needs --quantiser uniform");
      config.UsePerceptualSteps();
      for (int c = 0; c < kNumControls; ++c) {
        const double gain = kPerceptualGainMm[c];
        const double range = Info(c).max - Info(c).min;
        if (gain > 0 && step_mm > 0) {
          config.levels[c] = static_cast<uint16_t>(std::clamp(
              static_cast<int>(std::ceil(range * gain / step_mm)), kMinLevels, kMaxLevels));
        }
        if (gain > 0 && dead_zone_mm >= 0) config.dead_zone[c] = static_cast<float>(dead_zone_mm / gain);
        if (gain == 0 && pose_levels > 0) config.levels[c] = static_cast<uint16_t>(pose_levels);
        if (gain == 0 && pose_dead_zone >= 0) {
          config.dead_zone[c] = static_cast<float>(pose_dead_zone * range);
        }
      }
    } else if (quantiser != "uniform") {
      return InvalidArgument("--quantiser must be perceptual or uniform");
    }
    if (predictor == "previous") {
      config.predictor = Predictor::kPrevious;
    } else if (predictor == "linear") {
      config.predictor = Predictor::kLinear;
    } else if (predictor == "none") {
      config.predictor = Predictor::kNone;
    } else {
      return InvalidArgument("--predictor must be previous, linear or none");
    }

    MotorRecording recording;
    std::string input;
    std::optional<double> jitter_floor;
    if (synthetic) {
      if (!(duration > 0 && duration <= 3600))
        return InvalidArgument("--duration must be in (0, 3600]");
      if (!(jitter_correlation >= 0 && jitter_correlation < 1)) {
        return InvalidArgument("--jitter-correlation must be in [0, 1)");
      }
      PerformanceOptions options;
      options.seed = static_cast<uint64_t>(seed);
      options.duration_s = duration;
      options.jitter_correlation = jitter_correlation;
      if (!(jitter_sigma >= 0 && jitter_sigma <= 0.2)) {
        return InvalidArgument("--jitter-sigma must be in [0, 0.2]");
      }
      options.jitter_sigma = jitter_sigma;
      recording = GeneratePerformance(options);
      if (jitter_correlation == 0) {  // the floor assumes jitter independent per frame
        PerformanceOptions clean = options;
        clean.jitter_sigma = 0;
        jitter_floor = JitterEntropyFloorKbps(GeneratePerformance(clean), jitter_sigma, config);
      }
      input = "synthetic seed " + std::to_string(seed);
    } else {
      MIMIC_ASSIGN_OR_RETURN(recording, ReadMotorRecording(recording_path));
      input = recording_path;
    }
    if (recording.frames.empty()) return InvalidArgument("the input has no frames");
    config.frame_interval_us =
        static_cast<uint32_t>(std::lround(1e9 / recording.frame_rate_millihz));
    MIMIC_RETURN_IF_ERROR(ValidateConfig(config));
    if (!save_recording.empty())
      MIMIC_RETURN_IF_ERROR(WriteMotorRecording(save_recording, recording));

    ActivationFilterOptions filter;
    filter.strength = smoothing;
    if (filter_name == "one-euro") {
      filter.kind = FilterKind::kOneEuro;
    } else if (filter_name == "kalman") {
      filter.kind = FilterKind::kKalman;
    } else {
      return InvalidArgument("--filter must be one-euro or kalman");
    }
    MIMIC_RETURN_IF_ERROR(ValidateFilterOptions(filter));
    const MotorRecording raw = recording;
    recording = SmoothRecording(raw, filter);
    const SmoothingReport sm = MeasureSmoothing(raw, recording);

    MIMIC_ASSIGN_OR_RETURN(BitrateReport r, MeasureBitrate(recording, config, progress, surface));
    std::vector<AlternativeRow> alt;
    if (alternatives) alt = MeasureAlternatives(recording, config);
    std::optional<H264Reference> h264;
    if (!h264_video.empty()) {
      MIMIC_ASSIGN_OR_RETURN(h264, EncodeH264Reference(h264_video, static_cast<int>(crf)));
    }

    std::printf("input            %s: %lld frames, %.1f s at %.3f fps\n", input.c_str(),
                static_cast<long long>(r.frames), r.duration_s,
                recording.frame_rate_millihz / 1000.0);
    std::printf(
        "codec            %d frames/bundle, intra every <= %d frames, %s quantiser, %s prediction\n",
        config.frames_per_bundle, config.intra_period_frames,
        quantiser == "perceptual" ? "perceptual" : (std::to_string(levels) + "-level").c_str(),
        predictor.c_str());
    std::printf("smoothing        %s %.2f: still jitter %.5f -> %.5f of range (ratio %.3f, %lld "
                "samples); lag jaw %.1f ms, lids %.1f / %.1f ms\n",
                filter_name.c_str(), smoothing, sm.raw_still_jitter, sm.smoothed_still_jitter,
                sm.still_jitter_ratio, static_cast<long long>(sm.still_samples), sm.jaw_lag_ms,
                sm.lid_left_lag_ms, sm.lid_right_lag_ms);
    std::printf("payload          %.3f kbit/s  (%.1f bits/frame, %lld bytes)\n", r.payload_kbps,
                r.bits_per_frame, static_cast<long long>(r.payload_bytes));
    if (jitter_floor) {
      std::printf(
          "jitter floor     %.3f kbit/s: entropy of the quantised jitter alone "
          "(sigma %.4g, white)\n",
          *jitter_floor, jitter_sigma);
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
    std::printf("\n  --key adds %.2f bytes a packet (Sealed envelope, 16-byte tag)\n",
                r.sealing_bytes_per_packet);
    std::printf("intra            %lld frames, %.1f %% of the bits\n",
                static_cast<long long>(r.intra_frames), 100 * r.intra_bit_share);
    std::printf("error            max %.6f of range (%s), rms %.6f; 1/256 = %.6f\n",
                r.max_abs_error, std::string(Info(r.max_abs_error_control).name).c_str(),
                r.rms_error, 1.0 / 256);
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
      if (synthetic || !recording_path.empty()) {
        std::printf(
            "                 (the activation figures are from %s, not from this video: "
            "video input needs the sender pipeline)\n",
            input.c_str());
      }
    }
    if (!r.bit_exact) return Internal("decoder output differs from the encoder's reconstruction");
    if (!json_path.empty()) {
      MIMIC_RETURN_IF_ERROR(
          WriteFileAtomic(json_path, ReportJson(input, config, r, alt, h264, jitter_floor, filter, sm)));
    }
    if (!plot_path.empty()) {
      Series payload{"payload", r.window_time_s, r.window_payload_kbps, std::nullopt};
      Series wire{"wire IPv4", r.window_time_s, r.window_wire_kbps_ipv4, std::nullopt};
      ChartOptions options;
      options.title = "mimic-bitrate: " + input;
      options.x_label = "time (s)";
      options.y_label = "kbit/s";
      options.y_min = 0;
      MIMIC_RETURN_IF_ERROR(WritePng(plot_path, DrawLineChart({payload, wire}, options)));
    }
    return kExitOk;
  });
}
