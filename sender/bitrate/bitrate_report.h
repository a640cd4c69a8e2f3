// The measurements behind mimic-bitrate: runs the motor codec over a
// recording, decodes every bundle again, and accounts for the bytes a real
// session would put on the wire. Kept apart from the tool's main() so tests
// can check the figures.
//
// Wire accounting: each bundle becomes a real wire::Datagram{FramePacket}
// (proto/mimic/wire.proto) serialized with protobuf; its size plus 28 bytes
// (IPv4 + UDP headers) or 48 bytes (IPv6 + UDP) is what the link carries.
// With --key the Datagram is the plaintext of a Sealed datagram whose
// ciphertext is 16 bytes (the AEAD tag) longer; that Sealed Datagram is
// serialized too. Keepalives (one a second) are reported separately.
//
// Units: kbit/s are 1000 bit/s; errors are in units of each control's range
// (1/256 = half the default quantiser step).
// Thread-safety: functions of their arguments.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "common/base/status.h"
#include "common/codec/motor_codec.h"
#include "common/codec/motor_recording.h"

namespace mimic {

// Where a compact FramePacket datagram's bytes go besides the payload (wire
// v5, docs/wire-format.md), in order; unkeyed.
inline constexpr int kNumFramingParts = 7;
inline constexpr const char* kFramingPartNames[kNumFramingParts] = {
    "kind", "session id", "time", "first_frame", "count byte", "frame interval", "payload length"};

// ModelRampPredictor's figures (below).
struct RampModelMoves {
  double hold_moves_per_frame = 0;
  double ramp_moves_per_frame = 0;
  double ramp_flag_bits_per_move = 0;      // the flag's zeroth-order entropy
  double always_ramp_moves_per_frame = 0;  // no flag: always the slope from the last move
};

struct BitrateReport {
  double duration_s = 0;                // frames at the nominal rate
  double mean_capture_interval_ms = 0;  // what the frames' capture times say
  int64_t frames = 0;
  int64_t bundles = 0;
  int64_t intra_frames = 0;
  int64_t payload_bytes = 0;
  double payload_kbps = 0;
  double packets_per_s = 0;
  // FramePacket datagrams: compact framing + IP/UDP headers.
  double wire_kbps_ipv4 = 0, wire_kbps_ipv6 = 0;
  double sealed_wire_kbps_ipv4 = 0, sealed_wire_kbps_ipv6 = 0;  // with --key
  double keepalive_kbps_ipv4 = 0, keepalive_kbps_ipv6 = 0;
  // Mean bytes a packet per part of the framing (kFramingPartNames);
  // payload bytes excluded.
  std::array<double, kNumFramingParts> framing_bytes_per_packet{};
  double sealing_bytes_per_packet = 0;  // what --key adds (sequence, kind, tag; less the id)
  double bits_per_frame = 0;
  std::array<double, kNumControls> bits_per_frame_per_control{};  // ideal code length
  double intra_bit_share = 0;                                     // of the ideal code length
  double time_bits_per_frame = 0;  // per-frame capture time deviations
  // P-frame residuals that are not zero (a control moved off its
  // prediction), a frame, and their mean bits.
  double moves_per_frame = 0, bits_per_move = 0;
  double hold_floor_moves_per_frame = 0;         // HoldFloorMovesPerFrame, filled by mimic-bitrate
  double level_floor_moves_per_frame = 0;        // LevelHoldFloorMovesPerFrame, likewise
  double linear_floor_moves_per_frame = 0;       // LinearHoldFloorMovesPerFrame, likewise
  double ramp_floor_moves_per_frame = 0;         // RampHoldFloorMovesPerFrame, likewise
  double bundle_ramp_floor_moves_per_frame = 0;  // the same, ramps within the bundles
  double level_ramp_floor_moves_per_frame = 0;   // the same, moves to the codec's levels
  RampModelMoves ramp_model;                     // ModelRampPredictor, a bundle ahead
  // With a surface budget: exact error checks, and frames left over the bound.
  int64_t exact_checks = 0, bound_misses = 0;
  // Reconstruction error against the input, in units of the control's range.
  double max_abs_error = 0;
  int max_abs_error_control = 0;
  double rms_error = 0;
  std::array<double, kNumControls> max_abs_error_per_control{};
  bool bit_exact = false;  // the decoder reproduced the encoder's reconstruction
  // Where a viewer sees the error (surface_error.h), when measured: the
  // worst frame's largest vertex and eyelid displacement, mm.
  bool surface_measured = false;
  double max_vertex_error_mm = 0, max_lid_error_mm = 0;
  int64_t max_vertex_error_frame = 0;
  // Bitrate over time, one point per second of input.
  std::vector<double> window_time_s, window_payload_kbps, window_wire_kbps_ipv4;
};

// Runs `config` over `recording`. Fails only if the decoder rejects a bundle
// the encoder produced (a codec bug, reported as kInternal).
// `surface_error`: also settle the face for every frame (surface_error.h;
// about two static solves a frame).
StatusOr<BitrateReport> MeasureBitrate(const MotorRecording& recording,
                                       const MotorCodecConfig& config, bool show_progress = false,
                                       bool surface_error = false);

// One row of the alternatives table: bits a coding of the same quantised
// values would take.
struct AlternativeRow {
  std::string name;
  double payload_kbps = 0;
  double bits_per_frame = 0;
};
std::vector<AlternativeRow> MeasureAlternatives(const MotorRecording& recording,
                                                const MotorCodecConfig& config);

// The entropy, in kbit/s, of the quantised jitter alone: for each frame and
// control, H(q | clean value) where q quantises clean + N(0, (sigma *
// range)^2) clipped to the range. No codec can spend less on a recording
// with that jitter at that quantiser, even knowing the clean performance.
// The fewest moves a frame (HoldFloor below) for `recording`: every control
// held piecewise constant, each within its own bound alone (a face control:
// bound_mm of surface at its gain, kPerceptualGainMm; pose: 1/256 of its
// range), choosing each held value knowing the whole recording. Not a bound
// on the joint coder (errors of overlapping controls add, and may cancel),
// an estimate of how often the input leaves the bound.
double HoldFloorMovesPerFrame(const MotorRecording& recording, double bound_mm);

// The same floor on the codec's levels: a held face control sits on one
// of its `levels` (within bound_mm of surface of every frame it serves,
// alone), and head pose, which has no dead zone, moves whenever its
// nearest level changes. Still an estimate for the joint coder, but one
// its quantiser could reach control by control.
double LevelHoldFloorMovesPerFrame(const MotorRecording& recording, double bound_mm,
                                   const std::array<uint16_t, kNumControls>& levels);

// The fewest moves a frame for `recording` when each control is held
// piecewise LINEAR instead of constant: a move starts a segment with any
// value and any slope (per frame), and the segment serves frames while one
// line lies within each one's tolerance (HoldFloorMovesPerFrame's: a face
// control bound_mm of surface at its gain alone, pose 1/256 of its range),
// knowing the whole recording. Each such move sends two numbers, a value
// and a slope.
double LinearHoldFloorMovesPerFrame(const MotorRecording& recording, double bound_mm);

// The fewest moves a frame when each move sends ONE value (as a residual
// does) and the path between two moves either holds the earlier value and
// steps at the later move, or ramps straight from the one to the other,
// whichever serves (the same tolerances, knowing the whole recording). The
// moves' values lie on a grid of a quarter of the tolerance around their
// frames' inputs, and a ramp spans at most kRampFloorMaxFrames frames, so
// the figure is a little above the exact floor. It is at most the hold
// floor (up to the grid), and a slow ramp that the hold floor crosses in
// many moves costs it two. With frames_per_bundle > 0 a ramp only spans
// what a decoder that gets frames_per_bundle frames at once could draw:
// within a bundle (frames 0.., frames_per_bundle a bundle), or into one
// from the last frame of the bundle before, held; 0: knowing the whole
// recording.
inline constexpr int kRampFloorMaxFrames = 250;
// With `levels`, a move's value is one of the codec's levels within the
// tolerance of its input (pose: its nearest), as a residual on a held
// level is; the ramps between them leave the levels.
double RampHoldFloorMovesPerFrame(const MotorRecording& recording, double bound_mm,
                                  int frames_per_bundle,
                                  const std::array<uint16_t, kNumControls>* levels = nullptr);

// A causal model of a predictor that continues ramps, against the same
// model holding: each control alone within its floor tolerance (above), an
// encoder that keeps the prediction while it is within the tolerance and
// otherwise moves by whole steps of `levels`, to the value (within the
// tolerance) whose prediction serves most of the next `lookahead` frames.
// Holding, the prediction is the last value (on the levels). Ramping, the
// state is a value and a velocity in 1/256 steps, the prediction their
// sum, and at each move the encoder also chooses (a flag the decoder
// reads) between no velocity and the slope from the last move to this one;
// a zero residual continues the ramp, off the levels. Without the flag,
// always that slope.
RampModelMoves ModelRampPredictor(const MotorRecording& recording, double bound_mm,
                                  const std::array<uint16_t, kNumControls>& levels, int lookahead);

double JitterEntropyFloorKbps(const MotorRecording& clean, double sigma,
                              const MotorCodecConfig& config);

}  // namespace mimic
