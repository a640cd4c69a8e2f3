// The mimic-bitrate tool: what the activation stream costs. Runs the motor
// codec over a recording (or the scripted performance) and reports payload
// and wire bitrates, bits per frame and per control, the intra share and
// the reconstruction error on stdout; optionally the H.264 bitrate of a
// video for comparison, a JSON report and a PNG plot of bitrate over time.
// The activations are smoothed first, as mimic-send --smoothing does
// (errors are then against the smoothed ones). With `counters` it reads a running receiver's stats
// file instead (live_counters.h).
//
// The JSON report is one object: input, the codec's configuration, the
// BitrateReport's fields (numbers to 6 significant digits), the smoothing
// and what it did to the still jitter and the lag, per-control
// bits and errors, the alternatives, the H.264 yardstick and the
// per-second series, in that order; with --audio, "voice_call"; with
// --profile, "appearance" last.
//
// Thread-safety: one call at a time (it prints to stdout).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/base/status.h"
#include "common/codec/motor_codec.h"
#include "sender/bitrate/bitrate_report.h"
#include "sender/bitrate/h264_reference.h"
#include "sender/bitrate/smoothing_report.h"
#include "sender/bitrate/surface_budget.h"
#include "sender/map/activation_filter.h"

namespace mimic {

struct BitrateToolOptions {
  std::string recording, video, h264_video, json, plot, save_recording, counters;
  std::string predictor = "previous", filter = "one-euro", quantiser = "perceptual";
  // Perceptual quantiser variants to measure (defaults: the committed table).
  double step_mm = 0, dead_zone_mm = -1, pose_dead_zone = -1;
  // The joint surface bound (surface_budget.h), as mimic-send codes; off:
  // the per-control dead zones alone.
  bool surface_budget = true, exact_check = false;
  double bound_mm = kSurfaceBoundMm;
  int64_t pose_levels = 0;
  bool levels_given = false;             // --levels was given (it needs --quantiser uniform)
  bool surface = true;                   // measure the error on the face model's surface
  double smoothing = kDefaultSmoothing;  // as mimic-send --smoothing
  bool synthetic = false, alternatives = false, progress = true, follow = false;
  int64_t follow_lines = 0;
  int64_t frames_per_bundle = 10, intra_period = kStreamIntraPeriodFrames, levels = kDefaultLevels;
  int64_t seed = 1;
  int64_t crf = 23;
  double duration = 60, jitter_correlation = 0, jitter_sigma = 0.01;
  // Voice (voice_call_report.h): a speech WAV makes the report add the
  // whole call's wire rate, face, voice and framing apart.
  std::string audio, audio_mode = "1300";
  int64_t opus_bps = 12000, audio_packet_ms = 80;
  // The appearance (appearance_cost.h): a profile whose one-time transfer
  // is reported apart from the stream.
  std::string appearance_profile;
};

// The exit code, or the Status naming the bad option or input.
StatusOr<int> RunBitrateTool(const BitrateToolOptions& options);

std::string BitrateReportToJson(const std::string& input, const MotorCodecConfig& config,
                                const BitrateReport& report,
                                const std::vector<AlternativeRow>& alternatives,
                                const std::optional<H264Reference>& h264,
                                const std::optional<double>& jitter_floor,
                                const ActivationFilterOptions& filter,
                                const SmoothingReport& smoothing);

}  // namespace mimic
