// MotorEncoder / MotorDecoder: the activation-stream codec. Turns MotorFrames
// into EncodedBundles (one per FramePacket) and back. Bitstream in
// docs/bitstream.md (version 4).
//
// Per frame and control c with range [min_c, max_c] and L_c quantiser steps
// across it (default 128, i.e. step = range/128, error <= range/256):
//   q_c     = clamp(round((x_c - min_c) / (max_c - min_c) * L_c), 0, L_c)
//   x^_c    = min_c + q_c * (max_c - min_c) / L_c          (reconstruction)
// Intra frames code q_c - q(neutral_c). P frames code q_c - pred_c with
//   pred_c  = clamp(t_c + round(beta_c * i_ref), 0, L_c)
//   t_c     = one of (chosen per control from decoded history, by the
//             smallest recent mean |error|): the stream's predictor
//             (kPrevious: q_c(t-1); kLinear: 2 q_c(t-1) - q_c(t-2)), an
//             exponential average of q_c, or the rest value
//   i_ref   = the same-frame innovation (q - t) of the control's reference
//             (its mirror partner if coded earlier; the jaw for the other
//             mouth controls), beta_c a running least-squares gain;
// all in integer arithmetic. kNone predicts every frame from neutral.
// Residuals go through the adaptive binary range coder (range_coder.h):
// zero flag, sign (implied at the range ends), Exp-Golomb magnitude with
// adaptive prefix bits; a P frame's zero flags have models of their own per
// control, the other contexts use the control's activity class, its last
// residual and its reference's residual in the same frame. A P frame whose
// residuals are all zero costs one adaptive bit.
// Probability models and prediction history restart at every intra frame
// and carry across bundles in between, so a bundle needs every bundle since
// the last intra frame: after a gap in frame numbers the decoder refuses P
// frames (kUnavailable) until the next bundle that starts with an intra
// frame. Intra frames start bundles and are at most intra_period_frames
// apart.
//
// What the encoder codes is its choice, within a bound the decoder never
// sees: with a SurfaceBudget (surface_budget.h) it keeps each face control
// at its predicted value while the decoded face stays within the budget's
// bound of the input's, jointly over all controls, and otherwise moves the
// controls that err most to levels chosen from the rest of the bundle;
// without one, each control has its own dead zone (perceptual_steps.h).
//
// Frame times: a bundle carries the first frame's capture time and the
// nominal interval; per-frame deviations from first + k * interval are
// coded in kTimeQuantumUs units only when some frame deviates, each as its
// change from the previous frame's, predicted by the running mean change.
//
// The decoder reproduces the encoder's reconstruction bit-exactly (both
// compute x^ from the integer q with the same code). Every count, length and
// value read from a bundle is checked; a bad bundle returns kCorrupt and
// leaves the decoder's state untouched; decoded values are always finite
// and in range.
//
// Thread-safety: one owner per encoder/decoder; no shared state (a
// SurfaceBudget's exact error may keep state: one encoder at a time).
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include "common/base/status.h"
#include "common/codec/codec_types.h"
#include "common/codec/perceptual_steps.h"
#include "common/codec/surface_budget.h"

namespace mimic {

// kNone predicts every frame from the neutral value (no temporal
// prediction); it exists to measure what prediction buys.
enum class Predictor : uint8_t { kPrevious = 0, kLinear = 1, kNone = 2 };

inline constexpr uint32_t kBitstreamVersion = 4;
inline constexpr int kMinLevels = 16;
inline constexpr int kMaxLevels = 4096;
inline constexpr int kDefaultLevels = 128;
inline constexpr Micros kTimeQuantumUs = 1000;
inline constexpr int64_t kMaxTimeDeviationQuanta = 1000;  // |deviation| <= 1 s
// The senders' intra period (mimic-send, mimic-bitrate): a session's
// receiver reports loss, and an undecodable frame brings an intra frame at
// once (sender_session.h), so periodic intra frames only bound a refresh
// that never came; at 30 they were a tenth of the bits and restarted the
// adaptive models (docs/bitstream.md). The codec's presets keep 30.
inline constexpr int kStreamIntraPeriodFrames = 250;
// Frames of its bundle after a frame that guide where a control that must
// move goes (measured: 2 and 3 do as well as the whole bundle, 0 spends
// 3 % more; docs/bitstream.md).
inline constexpr int kLookaheadFrames = 2;

struct MotorCodecConfig {
  // Quantiser steps across each control's range; L_c in [kMinLevels, kMaxLevels].
  std::array<uint16_t, kNumControls> levels;
  int intra_period_frames = 30;  // intra frames at most this far apart (1..3600)
  int frames_per_bundle = 10;    // 1..kMaxFramesPerBundle
  uint32_t frame_interval_us = 33333;
  Predictor predictor = Predictor::kPrevious;
  // Encoder only (not sent): per control, in activation units, how far the
  // input may be from the predicted value and still be coded as it (a
  // dead zone: tracker jitter costs no bits); 0 = plain rounding. Face
  // controls the surface budget covers ignore it.
  std::array<float, kNumControls> dead_zone{};
  // Encoder only (not sent): the joint surface bound (surface_budget.h);
  // null: per-control dead zones alone.
  std::shared_ptr<const SurfaceBudget> surface;

  MotorCodecConfig() { levels.fill(kDefaultLevels); }
  // The perceptual quantiser (perceptual_steps.h, docs/bitstream.md
  // "Perceptual bound"): its steps and dead zones; the intra bundles then
  // name the table with a flag bit instead of carrying it.
  MotorCodecConfig& UsePerceptualSteps() {
    levels = kPerceptualLevels;
    dead_zone = kPerceptualDeadZone;
    return *this;
  }
  // ~10 frames a packet: the low-bitrate mode.
  static MotorCodecConfig LowBitrate();
  // One frame a packet: the low-latency mode.
  static MotorCodecConfig LowLatency();
};

// kInvalidArgument naming the violated constraint, or OK.
Status ValidateConfig(const MotorCodecConfig& config);

// Quantiser of one control (exposed for tests and the bitrate tool).
int QuantizeControl(int control, float value, int levels);
float DequantizeControl(int control, int q, int levels);

// Ideal code length (bits, from the adaptive models at coding time) spent
// by the encoder, for the bitrate tool's per-control breakdown.
struct EncoderStats {
  std::array<double, kNumControls> control_bits{};
  double frame_flag_bits = 0;  // the per-frame "all residuals zero" bit
  double time_bits = 0;
  double intra_bits = 0;  // all bits of intra frames (also counted above)
  int64_t moves = 0;      // P-frame residuals that are not zero
  double move_bits = 0;   // their bits (zero flag, sign, magnitude; also counted above)
  int64_t frames = 0;
  int64_t intra_frames = 0;
  int64_t bundles = 0;
  int64_t payload_bytes = 0;
  // With a surface budget: exact errors evaluated, and frames the encoder
  // could not bring within the bound (every face control at its nearest
  // level or beside it, and the error, exact or else linear, still above).
  int64_t exact_checks = 0;
  int64_t bound_misses = 0;
};

struct CodecState;     // prediction history + probability models (motor_codec.cc)
struct SurfaceLayout;  // the surface budget laid out for the encoder (motor_codec.cc)

class MotorEncoder {
 public:
  // MIMIC_CHECKs ValidateConfig(config): validate user input first.
  explicit MotorEncoder(const MotorCodecConfig& config = MotorCodecConfig());
  ~MotorEncoder();
  MotorEncoder(MotorEncoder&&) noexcept;
  MotorEncoder& operator=(MotorEncoder&&) noexcept;

  // Adds one frame. Returns the bundles completed by it: usually none or
  // one; two when a jump in frame numbers ends the pending bundle early
  // (the frame after the jump then starts an intra bundle). Non-finite or
  // out-of-range values are clamped (ClampToRange). What to code for a
  // frame is chosen once kLookaheadFrames more frames of its bundle are in
  // (or the bundle ends), so the work is spread over the frames.
  std::vector<EncodedBundle> Push(const MotorFrame& frame);
  // Emits the pending frames as a (short) bundle, if any.
  std::optional<EncodedBundle> Flush();
  // The next bundle starts with an intra frame (a receiver joined or lost sync).
  void ForceIntra() { force_intra_ = true; }

  // What the decoder will output for the frames of every bundle returned
  // so far, in order; the caller may clear it.
  std::vector<MotorFrame>& reconstruction() { return reconstruction_; }
  const EncoderStats& stats() const { return stats_; }
  const MotorCodecConfig& config() const { return config_; }
  int pending_frames() const { return static_cast<int>(pending_.size()); }

 private:
  using Levels = std::array<int32_t, kNumControls>;
  void EncodePending(std::vector<EncodedBundle>* out);
  // Whether a bundle starting at `first` with `frames` frames starts intra.
  bool StartsIntra(uint32_t first, uint32_t frames) const;
  // Chooses the levels of pending_[0 .. upto) not yet chosen, for a bundle
  // that starts intra or not (choices made for the other kind are redone).
  void Decide(size_t upto, bool intra);
  EncodedBundle EncodeFrames(const std::vector<MotorFrame>& frames,
                             const std::vector<Levels>& levels, bool intra, CodecState& state,
                             std::vector<MotorFrame>* recon, EncoderStats* stats) const;

  MotorCodecConfig config_;
  std::unique_ptr<CodecState> state_;
  std::vector<MotorFrame> pending_;
  std::vector<Levels> decided_;          // chosen levels of pending_'s first frames
  bool decided_intra_ = false;           // ... for a bundle that starts intra
  std::unique_ptr<CodecState> scratch_;  // the state after them
  EncoderStats decide_stats_;            // exact checks and misses of the choices
  std::unique_ptr<const SurfaceLayout> layout_;
  bool force_intra_ = true;
  bool have_intra_ = false;
  uint32_t last_intra_frame_ = 0;
  std::vector<MotorFrame> reconstruction_;
  EncoderStats stats_;
};

struct DecodedBundle {
  std::vector<MotorFrame> frames;  // frame_count frames, consecutive numbers
  bool intra = false;              // the first frame was an intra frame
};

class MotorDecoder {
 public:
  MotorDecoder();
  ~MotorDecoder();
  MotorDecoder(MotorDecoder&&) noexcept;
  MotorDecoder& operator=(MotorDecoder&&) noexcept;

  // Decodes one bundle. Bundles must arrive in frame order (the jitter
  // buffer reorders). Failures, none of which change the decoder's state
  // except the first:
  //   kUnavailable  P frames after a gap (or before the first intra): the
  //                 decoder waits for an intra bundle; waiting_for_intra().
  //   kInvalidArgument  a bundle at or before the last decoded frame
  //                 (duplicate or late); ignored.
  //   kCorrupt      the bundle fails validation.
  StatusOr<DecodedBundle> Decode(const EncodedBundle& bundle);

  bool waiting_for_intra() const { return !synced_; }
  // The frame number the next bundle must start with (when in sync).
  uint32_t next_frame() const { return next_frame_; }
  // Forget everything; the next bundle must start with an intra frame.
  void Reset();

 private:
  std::unique_ptr<CodecState> state_;
  bool synced_ = false;
  bool have_decoded_ = false;
  uint32_t next_frame_ = 0;
};

}  // namespace mimic
