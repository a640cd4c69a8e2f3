// ActivationFilter: per-control adaptive smoothing of the motor vector
// between the mapper and the encoder (SenderPipeline, on frames with a
// usable face), so the tracker's frame-to-frame
// jitter is neither sent (it is most of the bits on real clips) nor shown
// (the far face twitches). Strong while a control is still, out of the way
// while it moves fast, so blinks and jaw onsets keep their timing.
//
// Two filters, both per control, on values normalised by the control's
// range (u = x / (max − min)), time step dt from the frames' capture times:
//
// kOneEuro (Casiez, Roussel & Vogel, CHI 2012, "1€ filter"):
//   du  = (u − û_prev) / dt,  d̂u = d̂u_prev + a(f_d)·(du − d̂u_prev)
//   f_c = f_min + β·|d̂u|                          (cut-off in Hz)
//   û   = û_prev + a(f_c)·(u − û_prev),  a(f) = 1 / (1 + 1/(2π f dt))
// Still, f_c = f_min and the filter is a first-order low-pass at f_min;
// moving at speed |d̂u| (ranges/s) the cut-off rises and the lag falls.
//
// kKalman (constant velocity, innovation-adaptive): state (u, v),
//   predict  u ← u + v dt,  P ← F P Fᵀ + q·G Gᵀ  (white acceleration, G = (dt²/2, dt))
//   update   with measurement noise r; the acceleration variance q is
//            raised while the normalised innovation ν²/S exceeds 1
//            (q ← q₀·max(1, ν²/S)·…) so an onset is followed in a frame or
//            two instead of being averaged away.
//
// Strength s in [0, 1] (mimic-send --smoothing) sets the parameters
// (OneEuroFor, KalmanFor): s = 0 is off (the input passes unchanged, bit
// for bit); larger s lowers f_min (One Euro) or raises r/q (Kalman). Each
// control is filtered at its own strength, ControlStrength(c, s): the
// zygomatics at min(1, 2 s), the rest at s. The smile (the teacher's
// fits) jitters most and its filter opens on that jitter, so at 1 it lags
// 15 ms, about the jaw at 0.5, while jitter the filter lets through is
// what the codec pays for (docs/bitstream.md, "Smoothing").
// The default strength, the doubling and the choice of filter come from
// measurements on the committed recordings.
//
// Output is clamped to each control's range. A gap in capture time of
// more than kResetGapUs (a new session, a stall) restarts the filter from
// the next value, so it never smears across a jump.
//
// Units: activations as in the motor vector; times in microseconds.
// Thread-safety: not thread-safe; one owner calls Filter once per frame.
#pragma once

#include <array>
#include <cstdint>

#include "common/base/clock.h"
#include "common/base/status.h"
#include "common/motor/motor_set.h"

namespace mimic {

enum class FilterKind { kOneEuro, kKalman };

// mimic-send's and mimic-call's --smoothing default (docs/bitstream.md,
// "Smoothing": chosen from the measurements on the committed recordings).
inline constexpr double kDefaultSmoothing = 0.5;

struct ActivationFilterOptions {
  FilterKind kind = FilterKind::kOneEuro;
  double strength = 0.0;  // 0 = off .. 1 = strongest
};

// kInvalidArgument naming --smoothing when strength is outside [0, 1] or
// not finite.
Status ValidateFilterOptions(const ActivationFilterOptions& options);

class ActivationFilter {
 public:
  static constexpr Micros kResetGapUs = 500'000;

  // Parameters a strength maps to (exposed for the docs and tests).
  struct OneEuroParams {
    double min_cutoff_hz;  // f_min
    double beta;           // 1/range: cut-off Hz per range/s of speed
    double d_cutoff_hz;    // f_d, of the speed estimate
  };
  struct KalmanParams {
    double r;   // measurement noise variance, range²
    double q0;  // base acceleration variance, range²/s⁴
  };
  static OneEuroParams OneEuroFor(double strength);
  static KalmanParams KalmanFor(double strength);
  // The strength control c is filtered at for the user's `strength`.
  static double ControlStrength(int control, double strength);

  // MIMIC_CHECKs ValidateFilterOptions (validate user input first).
  explicit ActivationFilter(ActivationFilterOptions options = {});

  // The filtered vector for the frame captured at `capture_time_us`.
  MotorVector Filter(const MotorVector& x, Micros capture_time_us);
  void Reset() { started_ = false; }
  bool enabled() const { return options_.strength > 0; }
  const ActivationFilterOptions& options() const { return options_; }

 private:
  struct Channel {
    double u = 0, du = 0;                  // One Euro: value, speed estimate
    double v = 0, p00 = 0, p01 = 0, p11 = 0;  // Kalman: velocity, covariance
  };
  double OneEuroStep(Channel& ch, const OneEuroParams& p, double u, double dt) const;
  double KalmanStep(Channel& ch, const KalmanParams& p, double u, double dt) const;

  ActivationFilterOptions options_;
  std::array<OneEuroParams, kNumControls> euro_;  // per control (ControlStrength)
  std::array<KalmanParams, kNumControls> kalman_;
  bool started_ = false;
  Micros last_us_ = 0;
  std::array<Channel, kNumControls> ch_{};
};

}  // namespace mimic
