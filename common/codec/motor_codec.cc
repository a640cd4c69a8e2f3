#include "common/codec/motor_codec.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <string>
#include <utility>

#include "common/codec/range_coder.h"

namespace mimic {

// ---- shared state ----------------------------------------------------------

namespace {

constexpr int kPrefixContexts = 6;  // Exp-Golomb prefix bits 0..4, then shared
constexpr int kMaxPrefixBits = 13;  // magnitudes below 2^13 - 1 >= kMaxLevels
constexpr uint8_t kFlagIntra = 1u << 0;
constexpr uint8_t kFlagTime = 1u << 1;
constexpr uint8_t kFlagLevels = 1u << 2;
constexpr int kPredictorShift = 3;  // bits 3-4: Predictor
constexpr uint8_t kPredictorMask = 3u << kPredictorShift;
// Bit 5: the intra bundle uses the perceptual table (perceptual_steps.h)
// without sending it.
constexpr uint8_t kFlagPerceptual = 1u << 5;
// Bits 6-7: the bitstream version less 2 (0 in version 2, which had them
// reserved; 1 in version 3): the one field a decoder of another version
// can still read.
constexpr int kVersionShift = 6;
constexpr uint8_t kVersionBits = static_cast<uint8_t>((kBitstreamVersion - 2) << kVersionShift);
// Only intra bundles start with the flags byte: in a P bundle every field
// of it but the time bit is fixed by the intra bundle before (and the
// bundle's intra bit travels in its packet), so the time bit is the body's
// first coded bit instead (8 bits a packet less: 0.02 kbit/s at 10 frames
// a packet).
constexpr size_t kHeaderBytes = 1;
constexpr size_t kLevelsBytes = 2 * kNumControls;

struct MagnitudeModels {
  BitModel prefix[kPrefixContexts];
};

constexpr int kContextClasses = 5;

// What a control's previous residual was: 0, +1, -1, > 1, < -1.
int LastState(int32_t r) { return r == 0 ? 0 : r == 1 ? 1 : r == -1 ? 2 : r > 0 ? 3 : 4; }
int SignState(int32_t r) { return r == 0 ? 0 : r > 0 ? 1 : 2; }

// Context sets: index 0 for intra frames, 1 for P frames.
struct Models {
  BitModel frame_zero[2];  // [previous frame all zero]
  // [intra][class][...]: the class is the control's region in intra frames
  // and its activity (ActivityClass) in P frames, so controls that behave
  // alike share statistics and the models learn fast after every reset.
  BitModel intra_zero[kContextClasses][3][3];  // [region][last zero, +-1, larger][reference state]
  // A P frame's zero flags: whether a control moves this frame is mostly
  // its own habit (how fast it wanders out of the bound), so each control
  // has its own models.
  BitModel zero[kNumControls][3][3];                 // [control][last][reference state]
  BitModel sign[2][kContextClasses][3][3];           // [..][last sign][ref sign]
  MagnitudeModels magnitude[2][kContextClasses][2];  // [..][|last| > 1]
  BitModel time_zero, time_sign;
  MagnitudeModels time_magnitude;
  BitModel time_flag;  // a P bundle's "time deviations are coded"

  Models() {
    // Priors: in P frames a residual is most often zero, and almost surely
    // zero after a zero.
    for (auto& per_c : zero) {
      for (int last = 0; last < 3; ++last) {
        for (auto& m : per_c[last])
          m.p = static_cast<uint16_t>(last == 0 ? kProbOne * 15 / 16 : kProbOne / 2);
      }
    }
  }
};

// The control whose same-frame innovation predicts this one's: the mirror
// partner when it is coded first (expressions are mostly symmetric), else
// the jaw for the other mouth controls (lips move with the jaw in speech).
int ReferenceControl(int c) {
  const int m = Info(c).mirror;
  if (m < c) return m;
  if (Info(c).region == Region::kMouth && c != kJawOpen) return kJawOpen;
  return -1;
}

// Cross-control prediction gain, backward-adaptive: beta = Sxy / Sxx over
// an exponentially decaying window of past innovations, in 1/256 units.
// Integer arithmetic only, so encoder and decoder agree on every platform.
constexpr int kCrossDecayShift = 4;
constexpr int64_t kCrossScale = 16;
constexpr int64_t kCrossMinEnergy = 4 * kCrossScale;
constexpr int64_t kCrossMaxBeta = 2 * 256;
// Smoothed predictor: an exponential average with weight 1/2^kSmoothShift,
// in 1/kSmoothScale steps; errors decay with 1/2^kErrorDecayShift.
constexpr int32_t kSmoothScale = 16;
constexpr int kSmoothShift = 2;
constexpr int kErrorDecayShift = 3;
// Frame times: the running mean change of the deviation from one frame to
// the next, in 1/kTimeMeanScale quanta, with weight 1/2^kTimeMeanShift.
constexpr int32_t kTimeMeanScale = 16;
constexpr int kTimeMeanShift = 3;

}  // namespace

struct CodecState {
  std::array<uint16_t, kNumControls> levels{};
  Predictor predictor = Predictor::kPrevious;
  std::array<int32_t, kNumControls> q1{}, q2{};
  std::array<uint8_t, kNumControls> last_state{};
  std::array<int64_t, kNumControls> sxy{}, sxx{};
  // Backward-adaptive choice between the stream's predictor and a smoothed
  // value (better for a still control under white tracker noise).
  std::array<int32_t, kNumControls> smooth{};                              // q * kSmoothScale
  std::array<int32_t, kNumControls> err_main{}, err_smooth{}, err_rest{};  // decayed |error|
  bool prev_frame_zero = false;
  int32_t time_mean = 0;  // mean change of the time deviation, 1/kTimeMeanScale quanta
  Models models;
};

namespace {

int32_t NeutralQ(int c, int levels) { return QuantizeControl(c, Info(c).neutral, levels); }

void ResetForIntra(CodecState& s, const std::array<uint16_t, kNumControls>& levels,
                   Predictor predictor) {
  s.levels = levels;
  s.predictor = predictor;
  for (int c = 0; c < kNumControls; ++c) {
    s.q1[c] = s.q2[c] = NeutralQ(c, levels[c]);
    s.last_state[c] = 0;
    s.sxy[c] = s.sxx[c] = 0;
    s.smooth[c] = s.q1[c] * kSmoothScale;
    s.err_main[c] = s.err_smooth[c] = s.err_rest[c] = 0;
  }
  s.prev_frame_zero = false;
  s.time_mean = 0;
  s.models = Models();
}

int32_t MainPrediction(const CodecState& s, int c) {
  if (s.predictor == Predictor::kLinear) {
    return std::clamp(2 * s.q1[c] - s.q2[c], 0, static_cast<int32_t>(s.levels[c]));
  }
  return s.q1[c];
}

int32_t SmoothPrediction(const CodecState& s, int c) {
  return (s.smooth[c] + kSmoothScale / 2) / kSmoothScale;  // smooth >= 0
}

int32_t TemporalPrediction(const CodecState& s, int c, bool intra) {
  if (intra || s.predictor == Predictor::kNone) return NeutralQ(c, s.levels[c]);
  // The rest value wins for a still control whose noise is clipped at the
  // end of its range (an idle muscle); the smoothed value for unclipped noise.
  if (s.err_rest[c] < s.err_main[c] && s.err_rest[c] <= s.err_smooth[c]) {
    return NeutralQ(c, s.levels[c]);
  }
  return s.err_smooth[c] < s.err_main[c] ? SmoothPrediction(s, c) : MainPrediction(s, c);
}

// How much a control has been moving: its recent mean |residual| (of the
// best predictor), bucketed at 1/4, 3/4, 3/2 and 3 quantiser steps. The
// error accumulators hold 16 * 2^kErrorDecayShift * mean |error|.
int ActivityClass(const CodecState& s, int c) {
  const int32_t e = std::min({s.err_main[c], s.err_smooth[c], s.err_rest[c]});
  constexpr int32_t kUnit = 16 << kErrorDecayShift;
  if (e < kUnit / 4) return 0;
  if (e < kUnit * 3 / 4) return 1;
  if (e < kUnit * 3 / 2) return 2;
  if (e < kUnit * 3) return 3;
  return 4;
}

int32_t CrossPrediction(const CodecState& s, int c, int32_t reference_innovation) {
  if (s.sxx[c] < kCrossMinEnergy || reference_innovation == 0) return 0;
  const int64_t beta =
      std::clamp<int64_t>(s.sxy[c] * 256 / s.sxx[c], -kCrossMaxBeta, kCrossMaxBeta);
  const int64_t v = beta * reference_innovation;
  return static_cast<int32_t>(v >= 0 ? (v + 128) / 256 : -((-v + 128) / 256));
}

// The two directions of the binarisation share one description: IO::Bit
// codes (encoder) or reads (decoder) a bit and returns it.
struct EncodeIO {
  static constexpr bool kEncoding = true;
  RangeEncoder* rc;
  double* cost = nullptr;  // ideal bits are added here when set
  int Bit(BitModel& m, int bit) {
    if (cost) *cost += m.CostQ8(bit) / 256.0;
    rc->EncodeBit(m, bit);
    return bit;
  }
  uint32_t Bypass(uint32_t value, int bits) {
    if (cost) *cost += bits;
    rc->EncodeBypass(value, bits);
    return value;
  }
};

// A dry run of the coder: the models and the prediction state move as in
// coding, nothing is written (the levels' choice reads the state only).
struct DryIO {
  static constexpr bool kEncoding = true;
  double* cost = nullptr;
  int Bit(BitModel& m, int bit) {
    m.Update(bit);
    return bit;
  }
  uint32_t Bypass(uint32_t value, int) { return value; }
};

struct DecodeIO {
  static constexpr bool kEncoding = false;
  RangeDecoder* rc;
  int Bit(BitModel& m, int) { return rc->DecodeBit(m); }
  uint32_t Bypass(uint32_t, int bits) { return rc->DecodeBypass(bits); }
};

// Exp-Golomb order 0 of v in [0, max_v], adaptive prefix, bypass suffix.
template <class IO>
bool CodeMagnitude(IO& io, MagnitudeModels& m, uint32_t* v, uint32_t max_v) {
  int k = 0;
  if constexpr (IO::kEncoding) k = std::bit_width(*v + 1) - 1;
  int n = 0;
  while (io.Bit(m.prefix[std::min(n, kPrefixContexts - 1)], n < k)) {
    if (++n > kMaxPrefixBits) return false;
  }
  const uint32_t suffix = io.Bypass(IO::kEncoding ? (*v + 1) & ((1u << n) - 1) : 0, n);
  const uint32_t value = ((1u << n) | suffix) - 1;
  if (value > max_v) return false;
  *v = value;
  return true;
}

// A signed value given a prediction that leaves [lo, hi] for it.
// Returns false if the decoded value leaves that interval.
template <class IO>
bool CodeResidual(IO& io, BitModel& zero, BitModel& sign, MagnitudeModels& mag, int32_t lo,
                  int32_t hi, int32_t* r) {
  if (!io.Bit(zero, IO::kEncoding ? *r != 0 : 0)) {
    *r = 0;
    return true;
  }
  int negative;
  if (lo >= 0) {
    negative = 0;
  } else if (hi <= 0) {
    negative = 1;
  } else {
    negative = io.Bit(sign, IO::kEncoding ? *r < 0 : 0);
  }
  const int32_t limit = negative ? -lo : hi;
  if (limit <= 0) return false;
  uint32_t m = IO::kEncoding ? static_cast<uint32_t>(std::abs(*r)) - 1 : 0;
  if (!CodeMagnitude(io, mag, &m, static_cast<uint32_t>(limit - 1))) return false;
  *r = negative ? -static_cast<int32_t>(m + 1) : static_cast<int32_t>(m + 1);
  return true;
}

// One control's prediction given the same-frame innovations of the
// controls coded before it; *tpred receives its temporal part.
int32_t PredictControl(const CodecState& s, bool intra, int c,
                       const std::array<int32_t, kNumControls>& innovation, int32_t* tpred) {
  *tpred = TemporalPrediction(s, c, intra);
  const int ref = ReferenceControl(c);
  const int32_t cross = (intra || ref < 0) ? 0 : CrossPrediction(s, c, innovation[ref]);
  return std::clamp(*tpred + cross, 0, static_cast<int32_t>(s.levels[c]));
}

// Ideal bits (from the models at coding time) one frame cost, by part.
struct FrameCosts {
  std::array<double, kNumControls> control{};
  double frame_flag = 0;
  double move_bits = 0;  // P-frame residuals that are not zero
  int64_t moves = 0;
};

// Codes one frame's controls. For the encoder `q` holds the frame's values
// (chosen by LevelChooser); for the decoder it receives them. `costs`, when
// set, receives the ideal bits (encoder only).
template <class IO>
bool CodeFrame(IO& io, CodecState& s, bool intra, std::array<int32_t, kNumControls>& q,
               FrameCosts* costs) {
  const int t = intra ? 0 : 1;
  // Predictions are sequential: a control's prediction may use the
  // innovation (q - temporal prediction) of a control coded before it.
  std::array<int32_t, kNumControls> tpred{}, pred{}, r{}, innovation{};
  auto predict = [&](int c) { pred[c] = PredictControl(s, intra, c, innovation, &tpred[c]); };
  bool frame_zero = false;
  if (!intra) {
    bool all_zero = true;
    if constexpr (IO::kEncoding) {
      for (int c = 0; c < kNumControls; ++c) {
        predict(c);
        innovation[c] = q[c] - tpred[c];
        all_zero = all_zero && q[c] == pred[c];
      }
      io.cost = costs ? &costs->frame_flag : nullptr;
    }
    frame_zero = io.Bit(s.models.frame_zero[s.prev_frame_zero], all_zero);
  }
  for (int c = 0; c < kNumControls; ++c) {
    predict(c);
    if constexpr (IO::kEncoding) r[c] = q[c] - pred[c];
    if (!frame_zero) {
      if constexpr (IO::kEncoding) io.cost = costs ? &costs->control[c] : nullptr;
      const double before = costs ? costs->control[c] : 0;
      const int ref = ReferenceControl(c);
      const int ref_state = ref < 0 ? 0 : 1 + (r[ref] != 0);
      const int ref_sign = ref < 0 ? 0 : SignState(r[ref]);
      const int last = s.last_state[c];
      const int last_zero = last == 0 ? 0 : 1 + (last >= 3);
      const int last_sign = last == 0 ? 0 : (last == 1 || last == 3) ? 1 : 2;
      const int k = intra ? static_cast<int>(Info(c).region) : ActivityClass(s, c);
      BitModel& zero = intra ? s.models.intra_zero[k][last_zero][ref_state]
                             : s.models.zero[c][last_zero][ref_state];
      if (!CodeResidual(io, zero, s.models.sign[t][k][last_sign][ref_sign],
                        s.models.magnitude[t][k][last >= 3], -pred[c],
                        static_cast<int32_t>(s.levels[c]) - pred[c], &r[c])) {
        return false;
      }
      if (costs && !intra && r[c] != 0) {
        costs->move_bits += costs->control[c] - before;
        ++costs->moves;
      }
    } else {
      r[c] = 0;
    }
    const int32_t value = pred[c] + r[c];
    if (value < 0 || value > s.levels[c]) return false;
    q[c] = value;
    innovation[c] = value - tpred[c];
  }
  for (int c = 0; c < kNumControls; ++c) {
    s.last_state[c] = static_cast<uint8_t>(LastState(r[c]));
    if (intra) {
      s.smooth[c] = q[c] * kSmoothScale;
    } else if (s.predictor != Predictor::kNone) {
      // Scaled by 16 so the decay keeps precision; both stay below 2^31.
      s.err_main[c] +=
          16 * std::abs(q[c] - MainPrediction(s, c)) - (s.err_main[c] >> kErrorDecayShift);
      s.err_smooth[c] +=
          16 * std::abs(q[c] - SmoothPrediction(s, c)) - (s.err_smooth[c] >> kErrorDecayShift);
      s.err_rest[c] +=
          16 * std::abs(q[c] - NeutralQ(c, s.levels[c])) - (s.err_rest[c] >> kErrorDecayShift);
      s.smooth[c] += (q[c] * kSmoothScale - s.smooth[c]) >> kSmoothShift;
    }
    s.q2[c] = intra ? q[c] : s.q1[c];
    s.q1[c] = q[c];
    const int ref = ReferenceControl(c);
    if (!intra && ref >= 0) {
      s.sxy[c] +=
          int64_t{innovation[c]} * innovation[ref] * kCrossScale - (s.sxy[c] >> kCrossDecayShift);
      s.sxx[c] +=
          int64_t{innovation[ref]} * innovation[ref] * kCrossScale - (s.sxx[c] >> kCrossDecayShift);
    }
  }
  s.prev_frame_zero = frame_zero;
  return true;
}

// The time deviation d (quanta, |d| <= kMaxTimeDeviationQuanta) of a frame
// after the first of its bundle, given the previous frame's: a late frame
// delays the ones after it too, and a sender that runs off its nominal
// clock does so steadily, so what is coded is the change from the previous
// deviation less the running mean change.
int32_t PredictedDeviation(const CodecState& s, int32_t previous) {
  const int32_t m = s.time_mean;
  const int32_t change = m >= 0 ? (m + kTimeMeanScale / 2) / kTimeMeanScale
                                : -((-m + kTimeMeanScale / 2) / kTimeMeanScale);
  const auto max = static_cast<int32_t>(kMaxTimeDeviationQuanta);
  return std::clamp(previous + change, -max, max);
}

template <class IO>
bool CodeTime(IO& io, CodecState& s, int32_t previous, int32_t* d) {
  const auto max = static_cast<int32_t>(kMaxTimeDeviationQuanta);
  const int32_t pred = PredictedDeviation(s, previous);
  int32_t r = IO::kEncoding ? *d - pred : 0;
  if (!CodeResidual(io, s.models.time_zero, s.models.time_sign, s.models.time_magnitude,
                    -max - pred, max - pred, &r)) {
    return false;
  }
  *d = pred + r;
  return true;
}

// After every frame but a bundle's first, coded or not (then d = 0).
void UpdateTimeMean(CodecState& s, int32_t previous, int32_t d) {
  s.time_mean += (kTimeMeanScale * (d - previous) - s.time_mean) >> kTimeMeanShift;
}

// ---- encoder: what to code -------------------------------------------------

// A moved control's new level is the middle of the levels that stay within
// this share of the bound of its input, on its own, for as many of the
// bundle's coming frames as possible. All of it: what the others err by is
// the search's to settle (0.7, 0.85 and 1.0 measured; 1.0 spends least).
constexpr double kPlacementShare = 1.0;
// When a frame's error still exceeds the bound (the moved controls' errors
// add up), the search runs again with this much less room and the control
// that errs most at its nearest level.
constexpr double kRetryShrink = 0.85;

}  // namespace

// A surface budget laid out for the encoder's sums, once per encoder: the
// vertices any field moves get compact slots, in vertex order, apart for
// ordinary vertices (a vector each) and absolute ones (a magnitude each),
// and each field's entries are split alike (an absolute entry keeps the
// length of its vector).
struct SurfaceLayout {
  struct Entry {
    int32_t slot;
    float d[3];
  };
  struct Magnitude {
    int32_t slot;
    float norm;
  };
  struct Field {
    std::vector<Entry> vectors;
    std::vector<Magnitude> magnitudes;
  };
  int32_t vector_slots = 0, magnitude_slots = 0;
  std::array<Field, kNumMuscles> fields;
  std::array<std::vector<Field>, kNumMuscles> bins;

  explicit SurfaceLayout(const SurfaceBudget& b) {
    std::vector<int32_t> slot(b.vertex_count, -1);
    std::vector<char> used(b.vertex_count, 0);
    auto mark = [&](const std::vector<SurfaceBudget::Entry>& f) {
      for (const auto& e : f) used[e.vertex] = 1;
    };
    for (int c = 0; c < kNumMuscles; ++c) {
      mark(b.fields[c]);
      for (const auto& bin : b.field_bins[c]) mark(bin);
    }
    auto absolute = [&](int32_t v) { return !b.absolute.empty() && b.absolute[v] != 0; };
    for (int32_t v = 0; v < b.vertex_count; ++v) {
      if (used[v]) slot[v] = absolute(v) ? magnitude_slots++ : vector_slots++;
    }
    auto split = [&](const std::vector<SurfaceBudget::Entry>& f) {
      Field out;
      for (const auto& e : f) {
        if (absolute(e.vertex)) {
          out.magnitudes.push_back(
              {slot[e.vertex], std::sqrt(e.d[0] * e.d[0] + e.d[1] * e.d[1] + e.d[2] * e.d[2])});
        } else {
          out.vectors.push_back({slot[e.vertex], {e.d[0], e.d[1], e.d[2]}});
        }
      }
      return out;
    };
    for (int c = 0; c < kNumMuscles; ++c) {
      fields[c] = split(b.fields[c]);
      for (const auto& bin : b.field_bins[c]) bins[c].push_back(split(bin));
    }
  }
};

namespace {

// The worst error found by the linear form: where (a vector slot, or a
// magnitude slot when `magnitude`) and how much, mm.
struct WorstVertex {
  double mm = 0;
  int32_t slot = 0;
  bool magnitude = false;
};

// Chooses the levels the encoder codes for one frame (docs/bitstream.md,
// "Perceptual bound"). Every control starts at its prediction (a zero
// residual). Face controls under a surface budget stay there while the
// linear surface error of the whole face is within the bound; while it is
// not, the held control that contributes most at the worst vertex moves to
// its placement (kPlacementShare). The exact error, when the budget has
// one, then has the last word (else the linear one): above the bound, the
// control that errs most goes to its nearest level and the search repeats
// with less room. Other controls keep their prediction while it is within
// their dead zone (or is the nearest level).
class LevelChooser {
 public:
  // frames[0] is the frame to code; frames[1 .. count-1] follow it in its
  // bundle and guide where a moved control is placed.
  // `layout`: config.surface's, when it has one.
  LevelChooser(const CodecState& s, bool intra, const MotorFrame* frames, int count,
               const MotorCodecConfig& config, const SurfaceLayout* layout)
      : s_(s),
        intra_(intra),
        frames_(frames),
        count_(count),
        x_(frames[0].motor),
        config_(config),
        budget_(config.surface.get()),
        layout_(layout) {
    for (int c = 0; c < kNumControls; ++c) {
      nearest_[c] = QuantizeControl(c, x_[c], s.levels[c]);
      joint_[c] = budget_ != nullptr && c < kNumMuscles && !budget_->fields[c].empty() &&
                  budget_->gain_mm[c] > 0;
      const double tolerance = joint_[c] ? kPlacementShare * budget_->bound_mm / budget_->gain_mm[c]
                                         : config.dead_zone[c];
      target_[c] = Place(c, tolerance);
    }
    if (budget_) {
      MIMIC_CHECK(layout_ != nullptr);
      vectors_.assign(3 * static_cast<size_t>(layout_->vector_slots), 0.f);
      magnitudes_.assign(layout_->magnitude_slots, 0.f);
    }
  }

  std::array<int32_t, kNumControls> Choose(EncoderStats* stats) {
    std::array<int32_t, kNumControls> q{};
    double room = budget_ ? budget_->bound_mm : 0;
    for (;;) {
      const double linear_mm = Search(q, room);
      if (!budget_) return q;
      MotorVector decoded = x_;
      for (int c = 0; c < kNumControls; ++c) decoded[c] = DequantizeControl(c, q[c], s_.levels[c]);
      double error_mm = linear_mm;
      if (budget_->exact_error_mm) {
        ++stats->exact_checks;
        error_mm = budget_->exact_error_mm(x_, decoded);
      }
      if (error_mm <= budget_->bound_mm) return q;
      int worst = -1;
      double worst_mm = 0;
      for (int c = 0; c < kNumMuscles; ++c) {
        if (!joint_[c] || q[c] == nearest_[c]) continue;
        const double mm = std::fabs(double{decoded[c]} - x_[c]) * budget_->gain_mm[c];
        if (mm > worst_mm) worst_mm = mm, worst = c;
      }
      if (worst < 0) {
        // Every face control is at its nearest level: the last resort is
        // a level beside it where the errors of overlapping controls cancel.
        if (!refined_ && Refine(q)) {
          refined_ = true;
          continue;
        }
        ++stats->bound_misses;
        return q;
      }
      moved_[worst] = true;
      target_[worst] = nearest_[worst];
      room *= kRetryShrink;
    }
  }

 private:
  // The middle of the levels within `tolerance` of the input of frames 0..j
  // for the largest j; the nearest level when no level is.
  int32_t Place(int c, double tolerance) const {
    if (!(tolerance > 0)) return nearest_[c];
    double lo = x_[c] - tolerance, hi = x_[c] + tolerance;
    for (int j = 1; j < count_; ++j) {
      const double v = frames_[j].motor[c];
      const double next_lo = std::max(lo, v - tolerance), next_hi = std::min(hi, v + tolerance);
      if (next_lo > next_hi) break;
      lo = next_lo;
      hi = next_hi;
    }
    const int32_t levels = s_.levels[c];
    const double min = Info(c).min, range = double{Info(c).max} - Info(c).min;
    const auto qa = static_cast<int32_t>(std::ceil((lo - min) / range * levels));
    const auto qb = static_cast<int32_t>(std::floor((hi - min) / range * levels));
    const int32_t first = std::max(qa, 0), last = std::min(qb, levels);
    if (first > last) return nearest_[c];
    const auto mid = static_cast<int32_t>(std::nearbyint(((lo + hi) / 2 - min) / range * levels));
    return std::clamp(mid, first, last);
  }

  // Control c's field about its input (SurfaceBudget::field_bins).
  const SurfaceLayout::Field& Field(int c) const {
    const auto& bins = layout_->bins[c];
    if (bins.empty()) return layout_->fields[c];
    const double u = (double{x_[c]} - Info(c).min) / (double{Info(c).max} - Info(c).min);
    const int k = std::clamp(static_cast<int>(u * static_cast<double>(bins.size())), 0,
                             static_cast<int>(bins.size()) - 1);
    return bins[k];
  }

  // The linear error (surface_budget.h) follows `applied_`, the error each
  // face control is accounted at: a vector sum at each ordinary vertex, a
  // sum of magnitudes at each absolute one.
  void Apply(int c, float e) {
    const float delta = e - applied_[c];
    const float delta_abs = std::fabs(e) - std::fabs(applied_[c]);
    applied_[c] = e;
    const SurfaceLayout::Field& f = Field(c);
    if (delta != 0) {
      for (const SurfaceLayout::Entry& en : f.vectors) {
        float* v = &vectors_[3 * static_cast<size_t>(en.slot)];
        v[0] += delta * en.d[0];
        v[1] += delta * en.d[1];
        v[2] += delta * en.d[2];
      }
    }
    if (delta_abs != 0) {
      for (const SurfaceLayout::Magnitude& m : f.magnitudes)
        magnitudes_[m.slot] += delta_abs * m.norm;
    }
  }

  // Accounts every face control at its error for levels q.
  void ApplyAll(const std::array<int32_t, kNumControls>& q) {
    for (int c = 0; c < kNumMuscles; ++c) {
      if (joint_[c]) Apply(c, DequantizeControl(c, q[c], s_.levels[c]) - x_[c]);
    }
  }

  // The largest linear error and where.
  WorstVertex Worst() const {
    // The largest first (a loop the compiler vectorises), then its slot.
    const size_t n = vectors_.size() / 3;
    float worst2 = 0;
    for (size_t i = 0; i < n; ++i) {
      const float* v = &vectors_[3 * i];
      worst2 = std::max(worst2, v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    }
    float worst_magnitude = 0;
    for (float m : magnitudes_) worst_magnitude = std::max(worst_magnitude, m);
    WorstVertex w;
    if (worst_magnitude * worst_magnitude > worst2) {
      w.magnitude = true;
      w.mm = worst_magnitude;
      w.slot = static_cast<int32_t>(std::max_element(magnitudes_.begin(), magnitudes_.end()) -
                                    magnitudes_.begin());
      return w;
    }
    w.mm = std::sqrt(worst2);
    for (size_t i = 0; i < n; ++i) {
      const float* v = &vectors_[3 * i];
      if (v[0] * v[0] + v[1] * v[1] + v[2] * v[2] == worst2) {
        w.slot = static_cast<int32_t>(i);
        break;
      }
    }
    return w;
  }

  // How much control c's error adds to the error at w (0 if it does not
  // move that vertex).
  double Share(int c, const WorstVertex& w) const {
    const SurfaceLayout::Field& f = Field(c);
    const float e = applied_[c];
    if (w.magnitude) {
      const auto it =
          std::lower_bound(f.magnitudes.begin(), f.magnitudes.end(), w.slot,
                           [](const SurfaceLayout::Magnitude& m, int32_t s) { return m.slot < s; });
      return it == f.magnitudes.end() || it->slot != w.slot ? 0 : std::fabs(e) * it->norm;
    }
    const auto it =
        std::lower_bound(f.vectors.begin(), f.vectors.end(), w.slot,
                         [](const SurfaceLayout::Entry& en, int32_t s) { return en.slot < s; });
    if (it == f.vectors.end() || it->slot != w.slot) return 0;
    const float* v = &vectors_[3 * static_cast<size_t>(w.slot)];
    return e * (it->d[0] * v[0] + it->d[1] * v[1] + it->d[2] * v[2]);
  }

  double LinearError(const std::array<int32_t, kNumControls>& q) {
    ApplyAll(q);
    return Worst().mm;
  }

  // Coordinate descent of the linear error over the levels beside each
  // face control's nearest one; the chosen levels become the targets.
  // Returns whether any level changed.
  bool Refine(const std::array<int32_t, kNumControls>& q) {
    std::array<int32_t, kNumControls> r = q;
    double best = LinearError(r);
    bool changed = false;
    for (int pass = 0; pass < 3; ++pass) {
      bool improved = false;
      for (int c = 0; c < kNumMuscles; ++c) {
        if (!joint_[c]) continue;
        for (const int32_t level : {nearest_[c] - 1, nearest_[c], nearest_[c] + 1}) {
          if (level < 0 || level > s_.levels[c] || level == r[c]) continue;
          const int32_t keep = r[c];
          r[c] = level;
          const double e = LinearError(r);
          if (e < best) {
            best = e;
            improved = changed = true;
          } else {
            r[c] = keep;
          }
        }
      }
      if (!improved) break;
    }
    for (int c = 0; c < kNumMuscles; ++c) {
      if (joint_[c]) target_[c] = nearest_[c] = r[c];
    }
    return changed;
  }

  // Every control's level given which have moved, in coding order (the
  // cross-control prediction uses the innovations of earlier controls).
  void Predict(std::array<int32_t, kNumControls>& q) const {
    std::array<int32_t, kNumControls> innovation{};
    for (int c = 0; c < kNumControls; ++c) {
      int32_t tpred;
      const int32_t pred = PredictControl(s_, intra_, c, innovation, &tpred);
      const float dz = config_.dead_zone[c];
      const bool hold =
          !moved_[c] &&
          (joint_[c] || pred == nearest_[c] ||
           (dz > 0 && std::fabs(x_[c] - DequantizeControl(c, pred, s_.levels[c])) <= dz));
      q[c] = hold ? pred : target_[c];
      innovation[c] = q[c] - tpred;
    }
  }

  // Moves controls until the linear surface error is within `room` (or no
  // held control adds to it); returns that error, mm.
  double Search(std::array<int32_t, kNumControls>& q, double room) {
    for (;;) {
      Predict(q);
      if (!budget_) return 0;
      ApplyAll(q);
      const WorstVertex worst = Worst();
      const double error = worst.mm;
      if (error <= room) return error;
      // The held control that adds most to the error at the worst vertex.
      int best = -1;
      double best_share = 0;
      for (int c = 0; c < kNumMuscles; ++c) {
        if (!joint_[c] || moved_[c]) continue;
        const double share = Share(c, worst);
        if (share > best_share) best_share = share, best = c;
      }
      if (best < 0) return error;
      moved_[best] = true;
    }
  }

  const CodecState& s_;
  const bool intra_;
  const MotorFrame* frames_;
  const int count_;
  const MotorVector& x_;
  const MotorCodecConfig& config_;
  const SurfaceBudget* budget_;
  const SurfaceLayout* layout_;
  std::array<int32_t, kNumControls> nearest_{}, target_{};
  std::array<bool, kNumControls> joint_{}, moved_{};
  bool refined_ = false;
  std::array<float, kNumMuscles> applied_{};
  std::vector<float> vectors_;     // linear error at the vector slots, 3 floats each
  std::vector<float> magnitudes_;  // ... and at the magnitude slots
};

MotorVector Reconstruct(const CodecState& s, const std::array<int32_t, kNumControls>& q) {
  MotorVector v;
  for (int c = 0; c < kNumControls; ++c) v[c] = DequantizeControl(c, q[c], s.levels[c]);
  return v;
}

bool DefaultLevels(const std::array<uint16_t, kNumControls>& levels) {
  return std::all_of(levels.begin(), levels.end(), [](uint16_t l) { return l == kDefaultLevels; });
}

}  // namespace

// ---- config and quantiser --------------------------------------------------

MotorCodecConfig MotorCodecConfig::LowBitrate() {
  MotorCodecConfig c;
  c.frames_per_bundle = 10;
  return c;
}

MotorCodecConfig MotorCodecConfig::LowLatency() {
  MotorCodecConfig c;
  c.frames_per_bundle = 1;
  return c;
}

Status ValidateConfig(const MotorCodecConfig& config) {
  for (int c = 0; c < kNumControls; ++c) {
    if (config.levels[c] < kMinLevels || config.levels[c] > kMaxLevels) {
      return InvalidArgument("quantiser levels of " + std::string(Info(c).name) + " must be in [" +
                             std::to_string(kMinLevels) + ", " + std::to_string(kMaxLevels) +
                             "], got " + std::to_string(config.levels[c]));
    }
  }
  for (int c = 0; c < kNumControls; ++c) {
    const float dz = config.dead_zone[c];
    if (!(dz >= 0 && dz <= Info(c).max - Info(c).min)) {
      return InvalidArgument("dead zone of " + std::string(Info(c).name) +
                             " must be in [0, its range]");
    }
  }
  if (const SurfaceBudget* b = config.surface.get()) {
    if (!(b->bound_mm > 0)) return InvalidArgument("surface bound must be positive");
    if (b->vertex_count < 0) return InvalidArgument("surface vertex count must be non-negative");
    if (!b->absolute.empty() && b->absolute.size() != static_cast<size_t>(b->vertex_count)) {
      return InvalidArgument("surface absolute flags must be one a vertex");
    }
    for (int c = 0; c < kNumMuscles; ++c) {
      if (!b->fields[c].empty() && !(b->gain_mm[c] > 0)) {
        return InvalidArgument("surface field of " + std::string(Info(c).name) +
                               " needs a positive gain");
      }
      std::vector<const std::vector<SurfaceBudget::Entry>*> fields = {&b->fields[c]};
      for (const auto& bin : b->field_bins[c]) fields.push_back(&bin);
      if (!b->field_bins[c].empty() && b->fields[c].empty()) {
        return InvalidArgument("surface field bins of " + std::string(Info(c).name) +
                               " need its field");
      }
      for (const auto* field : fields) {
        int32_t previous = -1;
        for (const SurfaceBudget::Entry& e : *field) {
          if (e.vertex <= previous || e.vertex >= b->vertex_count) {
            return InvalidArgument("surface field of " + std::string(Info(c).name) +
                                   ": vertices must increase and lie below the vertex count");
          }
          previous = e.vertex;
        }
      }
    }
  }
  if (config.intra_period_frames < 1 || config.intra_period_frames > 3600) {
    return InvalidArgument("intra period must be in [1, 3600] frames, got " +
                           std::to_string(config.intra_period_frames));
  }
  if (config.frames_per_bundle < 1 ||
      config.frames_per_bundle > static_cast<int>(kMaxFramesPerBundle)) {
    return InvalidArgument("frames per bundle must be in [1, " +
                           std::to_string(kMaxFramesPerBundle) + "], got " +
                           std::to_string(config.frames_per_bundle));
  }
  if (config.intra_period_frames < config.frames_per_bundle) {
    return InvalidArgument("intra period (" + std::to_string(config.intra_period_frames) +
                           " frames) must be at least the bundle length (" +
                           std::to_string(config.frames_per_bundle) +
                           " frames): intra frames start bundles");
  }
  if (config.frame_interval_us < 1000 || config.frame_interval_us > 1000000) {
    return InvalidArgument("frame interval must be in [1000, 1000000] us, got " +
                           std::to_string(config.frame_interval_us));
  }
  return Status::Ok();
}

int QuantizeControl(int control, float value, int levels) {
  const ControlInfo& info = Info(control);
  if (!std::isfinite(value)) value = info.neutral;
  const double range = static_cast<double>(info.max) - static_cast<double>(info.min);
  const double q = std::nearbyint((static_cast<double>(value) - info.min) / range * levels);
  return static_cast<int>(std::clamp(q, 0.0, static_cast<double>(levels)));
}

float DequantizeControl(int control, int q, int levels) {
  const ControlInfo& info = Info(control);
  const double range = static_cast<double>(info.max) - static_cast<double>(info.min);
  const double x = info.min + range * q / levels;
  return std::clamp(static_cast<float>(x), info.min, info.max);
}

// ---- encoder ---------------------------------------------------------------

MotorEncoder::MotorEncoder(const MotorCodecConfig& config)
    : config_(config),
      state_(std::make_unique<CodecState>()),
      scratch_(std::make_unique<CodecState>()) {
  MIMIC_CHECK(ValidateConfig(config).ok());
  if (config.surface) layout_ = std::make_unique<const SurfaceLayout>(*config.surface);
}
MotorEncoder::~MotorEncoder() = default;
MotorEncoder::MotorEncoder(MotorEncoder&&) noexcept = default;
MotorEncoder& MotorEncoder::operator=(MotorEncoder&&) noexcept = default;

std::vector<EncodedBundle> MotorEncoder::Push(const MotorFrame& frame) {
  std::vector<EncodedBundle> out;
  if (!pending_.empty() && frame.frame_number != pending_.back().frame_number + 1) {
    EncodePending(&out);
    force_intra_ = true;
  }
  MotorFrame clean = frame;
  clean.motor = ClampToRange(frame.motor);
  pending_.push_back(clean);
  if (static_cast<int>(pending_.size()) >= config_.frames_per_bundle) {
    EncodePending(&out);
  } else if (pending_.size() > static_cast<size_t>(kLookaheadFrames)) {
    // Chosen as if the bundle ran to its full length, as it usually does.
    Decide(pending_.size() - kLookaheadFrames,
           StartsIntra(pending_.front().frame_number, config_.frames_per_bundle));
  }
  return out;
}

bool MotorEncoder::StartsIntra(uint32_t first, uint32_t frames) const {
  return force_intra_ || !have_intra_ ||
         (first - last_intra_frame_) + frames - 1 >=
             static_cast<uint32_t>(config_.intra_period_frames);
}

void MotorEncoder::Decide(size_t upto, bool intra) {
  if (!decided_.empty() && decided_intra_ != intra) {
    decided_.clear();
    decide_stats_ = EncoderStats();
  }
  if (decided_.empty()) {
    decided_intra_ = intra;
    *scratch_ = *state_;
    if (intra) ResetForIntra(*scratch_, config_.levels, config_.predictor);
  }
  while (decided_.size() < upto) {
    const size_t k = decided_.size();
    const bool frame_intra = intra && k == 0;
    const int ahead = static_cast<int>(std::min(pending_.size() - k - 1, size_t{kLookaheadFrames}));
    Levels q =
        LevelChooser(*scratch_, frame_intra, pending_.data() + k, ahead + 1, config_, layout_.get())
            .Choose(&decide_stats_);
    DryIO io;
    MIMIC_CHECK(CodeFrame(io, *scratch_, frame_intra, q, nullptr));
    decided_.push_back(q);
  }
}

std::optional<EncodedBundle> MotorEncoder::Flush() {
  std::vector<EncodedBundle> out;
  EncodePending(&out);
  if (out.empty()) return std::nullopt;
  MIMIC_CHECK(out.size() == 1);
  return std::move(out.front());
}

void MotorEncoder::EncodePending(std::vector<EncodedBundle>* out) {
  if (pending_.empty()) return;
  const uint32_t first = pending_.front().frame_number;
  const uint32_t n = static_cast<uint32_t>(pending_.size());
  const bool intra = StartsIntra(first, n);
  Decide(n, intra);
  // Encode on a copy: if the payload would exceed the bundle limit, split.
  CodecState trial = *state_;
  std::vector<MotorFrame> recon;
  EncoderStats stats;
  EncodedBundle bundle = EncodeFrames(pending_, decided_, intra, trial, &recon, &stats);
  if (bundle.payload.size() > kMaxBundlePayloadBytes && n > 1) {
    decided_.clear();
    decide_stats_ = EncoderStats();
    std::vector<MotorFrame> all;
    all.swap(pending_);
    const size_t half = all.size() / 2;
    pending_.assign(all.begin(), all.begin() + half);
    EncodePending(out);
    pending_.assign(all.begin() + half, all.end());
    EncodePending(out);
    return;
  }
  // A single frame always fits: see kMaxBundlePayloadBytes.
  MIMIC_CHECK(bundle.payload.size() <= kMaxBundlePayloadBytes);
  *state_ = trial;
  if (intra) {
    have_intra_ = true;
    last_intra_frame_ = first;
    force_intra_ = false;
  }
  for (int c = 0; c < kNumControls; ++c) stats_.control_bits[c] += stats.control_bits[c];
  stats_.frame_flag_bits += stats.frame_flag_bits;
  stats_.time_bits += stats.time_bits;
  stats_.intra_bits += stats.intra_bits;
  stats_.frames += n;
  stats_.intra_frames += intra ? 1 : 0;
  stats_.bundles += 1;
  stats_.payload_bytes += static_cast<int64_t>(bundle.payload.size());
  stats_.exact_checks += decide_stats_.exact_checks;
  stats_.bound_misses += decide_stats_.bound_misses;
  stats_.moves += stats.moves;
  stats_.move_bits += stats.move_bits;
  reconstruction_.insert(reconstruction_.end(), recon.begin(), recon.end());
  pending_.clear();
  decided_.clear();
  decide_stats_ = EncoderStats();
  out->push_back(std::move(bundle));
}

EncodedBundle MotorEncoder::EncodeFrames(const std::vector<MotorFrame>& frames,
                                         const std::vector<Levels>& levels, bool intra,
                                         CodecState& state, std::vector<MotorFrame>* recon,
                                         EncoderStats* stats) const {
  MIMIC_CHECK(levels.size() == frames.size());
  EncodedBundle bundle;
  bundle.first_frame = frames.front().frame_number;
  bundle.frame_count = static_cast<uint32_t>(frames.size());
  bundle.capture_time_us = frames.front().capture_time_us;
  bundle.frame_interval_us = config_.frame_interval_us;
  bundle.starts_with_intra = intra;

  std::vector<int32_t> deviation(frames.size(), 0);
  bool any_deviation = false;
  for (size_t k = 1; k < frames.size(); ++k) {
    const Micros nominal =
        bundle.capture_time_us + static_cast<Micros>(k) * config_.frame_interval_us;
    const double d =
        std::nearbyint(static_cast<double>(frames[k].capture_time_us - nominal) / kTimeQuantumUs);
    deviation[k] = static_cast<int32_t>(std::clamp(d, -static_cast<double>(kMaxTimeDeviationQuanta),
                                                   double(kMaxTimeDeviationQuanta)));
    any_deviation = any_deviation || deviation[k] != 0;
  }

  const bool perceptual = intra && config_.levels == kPerceptualLevels;
  const bool custom_levels = intra && !perceptual && !DefaultLevels(config_.levels);
  uint8_t flags = 0;
  if (intra) flags |= kFlagIntra;
  if (any_deviation) flags |= kFlagTime;
  if (custom_levels) flags |= kFlagLevels;
  if (perceptual) flags |= kFlagPerceptual;
  flags |= static_cast<uint8_t>(static_cast<uint8_t>(intra ? config_.predictor : state.predictor)
                                << kPredictorShift);
  flags |= kVersionBits;
  std::string& out = bundle.payload;
  if (intra) out.push_back(static_cast<char>(flags));
  if (custom_levels) {
    for (uint16_t l : config_.levels) {
      out.push_back(static_cast<char>(l & 0xFF));
      out.push_back(static_cast<char>(l >> 8));
    }
  }
  if (intra) ResetForIntra(state, config_.levels, config_.predictor);

  RangeEncoder rc;
  EncodeIO io{&rc};
  if (!intra) {
    double time_flag_cost = 0;
    io.cost = &time_flag_cost;
    io.Bit(state.models.time_flag, any_deviation);
    io.cost = nullptr;
    stats->time_bits += time_flag_cost;
  }
  for (size_t k = 0; k < frames.size(); ++k) {
    const bool frame_intra = intra && k == 0;
    FrameCosts costs;
    double time_cost = 0;
    if (k > 0) {
      if (any_deviation) {
        io.cost = &time_cost;
        MIMIC_CHECK(CodeTime(io, state, deviation[k - 1], &deviation[k]));
      }
      UpdateTimeMean(state, deviation[k - 1], deviation[k]);
    }
    std::array<int32_t, kNumControls> q = levels[k];
    MIMIC_CHECK(CodeFrame(io, state, frame_intra, q, &costs));
    io.cost = nullptr;

    MotorFrame r;
    r.frame_number = frames[k].frame_number;
    r.capture_time_us = bundle.capture_time_us +
                        static_cast<Micros>(k) * config_.frame_interval_us +
                        static_cast<Micros>(deviation[k]) * kTimeQuantumUs;
    r.motor = Reconstruct(state, q);
    recon->push_back(r);

    double frame_bits = costs.frame_flag + time_cost;
    for (int c = 0; c < kNumControls; ++c) {
      stats->control_bits[c] += costs.control[c];
      frame_bits += costs.control[c];
    }
    stats->frame_flag_bits += costs.frame_flag;
    stats->move_bits += costs.move_bits;
    stats->moves += costs.moves;
    stats->time_bits += time_cost;
    if (frame_intra) stats->intra_bits += frame_bits;
  }
  out += rc.Finish();
  // A packet's payload is never empty (docs/wire-format.md): a P bundle
  // that codes to nothing (every frame held, times on the clock) sends one
  // zero byte, which the decoder reads as it would the implicit ones.
  if (out.empty()) out.push_back('\0');
  return bundle;
}

// ---- decoder ---------------------------------------------------------------

MotorDecoder::MotorDecoder() : state_(std::make_unique<CodecState>()) {}
MotorDecoder::~MotorDecoder() = default;
MotorDecoder::MotorDecoder(MotorDecoder&&) noexcept = default;
MotorDecoder& MotorDecoder::operator=(MotorDecoder&&) noexcept = default;

void MotorDecoder::Reset() {
  *state_ = CodecState();
  synced_ = false;
  have_decoded_ = false;
  next_frame_ = 0;
}

StatusOr<DecodedBundle> MotorDecoder::Decode(const EncodedBundle& bundle) {
  if (bundle.frame_count < 1 || bundle.frame_count > kMaxFramesPerBundle) {
    return Corrupt("bundle frame count " + std::to_string(bundle.frame_count) + " outside [1, " +
                   std::to_string(kMaxFramesPerBundle) + "]");
  }
  if (bundle.payload.size() > kMaxBundlePayloadBytes) {
    return Corrupt("bundle payload of " + std::to_string(bundle.payload.size()) +
                   " bytes exceeds " + std::to_string(kMaxBundlePayloadBytes));
  }
  if (bundle.payload.empty()) return Corrupt("empty bundle payload");
  if (bundle.frame_interval_us < 1000 || bundle.frame_interval_us > 1000000) {
    return Corrupt("frame interval " + std::to_string(bundle.frame_interval_us) +
                   " us outside [1000, 1000000]");
  }
  // Times stay far from int64 overflow: 2^62 us is 146000 years.
  if (bundle.capture_time_us < 0 || bundle.capture_time_us > (Micros{1} << 62)) {
    return Corrupt("capture time out of range");
  }
  // Only an intra bundle has a flags byte; a P bundle's fields are the
  // intra bundle's before it (and its time bit is coded in the body).
  const auto* bytes = reinterpret_cast<const uint8_t*>(bundle.payload.data());
  const bool intra = bundle.starts_with_intra;
  const uint8_t flags = intra ? bytes[0] : 0;
  Predictor predictor = state_->predictor;
  if (intra) {
    if ((flags >> kVersionShift) != (kVersionBits >> kVersionShift)) {
      const int version = (flags >> kVersionShift) + 2;
      return Unsupported("bundle of bitstream version " + std::to_string(version) +
                         "; this decoder reads version " + std::to_string(kBitstreamVersion));
    }
    if (!(flags & kFlagIntra)) return Corrupt("intra bundle without the intra flag");
    const int predictor_bits = (flags & kPredictorMask) >> kPredictorShift;
    if (predictor_bits > static_cast<int>(Predictor::kNone)) return Corrupt("unknown predictor");
    predictor = static_cast<Predictor>(predictor_bits);
    if ((flags & kFlagPerceptual) && (flags & kFlagLevels)) {
      return Corrupt("perceptual table flag with a table");
    }
  }

  // Order: stale bundles are ignored; a gap loses sync until an intra bundle.
  if (have_decoded_) {
    const int32_t ahead = static_cast<int32_t>(bundle.first_frame - next_frame_);
    if (ahead < 0) {
      return InvalidArgument("stale bundle: frame " + std::to_string(bundle.first_frame) +
                             " is before the next expected frame " + std::to_string(next_frame_));
    }
    if (ahead > 0 && !intra) synced_ = false;
  }
  if (!intra && !synced_) {
    return Unavailable("P frames at frame " + std::to_string(bundle.first_frame) +
                       " after a gap: waiting for an intra frame");
  }
  size_t pos = intra ? kHeaderBytes : 0;
  std::array<uint16_t, kNumControls> levels;
  levels.fill(kDefaultLevels);
  if (flags & kFlagPerceptual) levels = kPerceptualLevels;
  if (flags & kFlagLevels) {
    if (bundle.payload.size() < pos + kLevelsBytes) return Corrupt("truncated quantiser table");
    for (int c = 0; c < kNumControls; ++c) {
      levels[c] = static_cast<uint16_t>(bytes[pos] | (bytes[pos + 1] << 8));
      pos += 2;
      if (levels[c] < kMinLevels || levels[c] > kMaxLevels) {
        return Corrupt("quantiser levels " + std::to_string(levels[c]) + " of " +
                       std::string(Info(c).name) + " out of range");
      }
    }
  }

  CodecState s = *state_;
  if (intra) ResetForIntra(s, levels, predictor);
  RangeDecoder rc(std::string_view(bundle.payload).substr(pos));
  DecodeIO io{&rc};
  DecodedBundle result;
  result.intra = intra;
  result.frames.reserve(bundle.frame_count);
  const bool timed = intra ? (flags & kFlagTime) != 0 : io.Bit(s.models.time_flag, 0) != 0;
  int32_t deviation = 0;
  for (uint32_t k = 0; k < bundle.frame_count; ++k) {
    if (k > 0) {
      const int32_t previous = deviation;
      if (timed && !CodeTime(io, s, previous, &deviation)) {
        return Corrupt("frame time deviation out of range in frame " + std::to_string(k));
      }
      UpdateTimeMean(s, previous, deviation);
    }
    std::array<int32_t, kNumControls> q{};
    if (!CodeFrame(io, s, intra && k == 0, q, nullptr)) {
      return Corrupt("control value out of range in frame " + std::to_string(k));
    }
    MotorFrame f;
    f.frame_number = bundle.first_frame + k;
    f.capture_time_us = bundle.capture_time_us + static_cast<Micros>(k) * bundle.frame_interval_us +
                        static_cast<Micros>(deviation) * kTimeQuantumUs;
    f.motor = Reconstruct(s, q);
    if (!IsInRange(f.motor)) return Internal("reconstruction out of range");
    result.frames.push_back(f);
  }
  if (!rc.FinishedCleanly()) {
    return Corrupt("bundle payload length does not match its contents (" +
                   std::to_string(bundle.payload.size()) + " bytes, decoder read " +
                   std::to_string(rc.bytes_read() + pos) + ")");
  }
  *state_ = s;
  synced_ = true;
  have_decoded_ = true;
  next_frame_ = bundle.first_frame + bundle.frame_count;
  return result;
}

}  // namespace mimic
