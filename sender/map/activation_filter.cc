#include "sender/map/activation_filter.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace mimic {
namespace {

constexpr double kPi = 3.14159265358979323846;

double Alpha(double cutoff_hz, double dt) {
  const double tau = 1.0 / (2.0 * kPi * cutoff_hz);
  return 1.0 / (1.0 + tau / dt);
}

double Range(int c) { return static_cast<double>(Info(c).max - Info(c).min); }

}  // namespace

Status ValidateFilterOptions(const ActivationFilterOptions& o) {
  if (!std::isfinite(o.strength) || o.strength < 0 || o.strength > 1) {
    return InvalidArgument("--smoothing must be in 0..1, got " + std::to_string(o.strength));
  }
  return Status::Ok();
}

// One parameter family, scaled by k = 0.16^s: f_min = 2.5 k Hz, β = 100 k,
// f_d = 1.25 k Hz (s = 0.5: 1 Hz, 40, 0.5 Hz). Smaller k is smoother and
// slower. Chosen on the committed recordings at their own frame spacing
// (40 ms at 25 fps; docs/bitstream.md, "Smoothing"). The speed estimate's
// cut-off matters most: tracker jitter alone moves a still control at
// about 0.2 range/s frame to frame, and an f_d of a few Hz follows it,
// so the cut-off opens to the jitter; at 0.5 Hz it follows the movements
// that last (a jaw opening, a blink's closure), so β can be high and the
// onsets keep their timing.
ActivationFilter::OneEuroParams ActivationFilter::OneEuroFor(double s) {
  const double k = std::pow(0.16, s);
  return {2.5 * k, 100.0 * k, 1.25 * k};
}

// Measurement noise (0.02 s range)², a base acceleration of 1 range²/s⁴,
// which at 40 ms a frame lets a still control drift by a few thousandths
// of its range a frame; the innovation test lifts it on onsets. (The 10⁴
// first fitted on processing times 3-8 ms apart let a 40 ms frame follow
// the jitter: ratio 0.99 on the recordings.)
ActivationFilter::KalmanParams ActivationFilter::KalmanFor(double s) {
  const double sigma = 0.02 * s;
  return {sigma * sigma, 1.0};
}

// The zygomatics at twice the user's strength (at most 1), measured on
// the committed recordings (docs/bitstream.md, "Smoothing"): the smile
// (the teacher's fits) jitters most and its filter opens on that jitter,
// so at 1 the worst recording's smile lags 15 ms, about the jaw's at 0.5
// (14 ms), and the zygomatics carried a fifth of the payload at 0.5.
// The frontalis too, since the observer sets the brows' height (its
// jitter added 0.05-0.12 kbit/s): at twice the strength the first 1500
// frames of franck / cap12 cost 0.604 / 0.573 kbit/s instead of 0.633 /
// 0.610, the brows reading 0.928 / 0.855 against the observer instead of
// 0.931 / 0.858 (mimic-send --realtime=false, mimic-bitrate, mimic-fidelity).
// The lids, as calm at the same lag, stay at the user's strength: at 0.7
// of it a short blink no longer closes half way
// (observed_face_video_test, 4 of franck's 6 blinks shown). The other
// controls lag more than the jaw at any strength above the user's (the
// jaw 46 ms at 1), so they keep it.
double ActivationFilter::ControlStrength(int c, double s) {
  const bool smile = c == kZygomaticMajorL || c == kZygomaticMajorR;
  const bool brow = c >= kFrontalisInnerL && c <= kFrontalisOuterR;
  return (smile || brow) ? std::min(1.0, 2 * s) : s;
}

ActivationFilter::ActivationFilter(ActivationFilterOptions options) : options_(options) {
  MIMIC_CHECK(ValidateFilterOptions(options_).ok());
  for (int c = 0; c < kNumControls; ++c) {
    const double s = ControlStrength(c, options_.strength);
    euro_[c] = OneEuroFor(s);
    kalman_[c] = KalmanFor(s);
  }
}

double ActivationFilter::OneEuroStep(Channel& ch, const OneEuroParams& p, double u,
                                     double dt) const {
  const double du = (u - ch.u) / dt;
  ch.du += Alpha(p.d_cutoff_hz, dt) * (du - ch.du);
  const double cutoff = p.min_cutoff_hz + p.beta * std::fabs(ch.du);
  ch.u += Alpha(cutoff, dt) * (u - ch.u);
  return ch.u;
}

double ActivationFilter::KalmanStep(Channel& ch, const KalmanParams& p, double u, double dt) const {
  // Predict.
  const double x = ch.u + ch.v * dt;
  double p00 = ch.p00 + dt * (2 * ch.p01 + dt * ch.p11);
  double p01 = ch.p01 + dt * ch.p11;
  double p11 = ch.p11;
  const double g0 = 0.5 * dt * dt, g1 = dt;
  const double nu = u - x;
  // An innovation far outside what the model expects is an onset: let the
  // process noise follow it instead of averaging the onset away.
  const double s_base = p00 + p.q0 * g0 * g0 + p.r;
  const double boost = std::clamp(nu * nu / s_base, 1.0, 1e6);
  const double q = p.q0 * boost;
  p00 += q * g0 * g0;
  p01 += q * g0 * g1;
  p11 += q * g1 * g1;
  // Update.
  const double s = p00 + p.r;
  const double k0 = p00 / s, k1 = p01 / s;
  ch.u = x + k0 * nu;
  ch.v += k1 * nu;
  ch.p00 = (1 - k0) * p00;
  ch.p01 = (1 - k0) * p01;
  ch.p11 = p11 - k1 * p01;
  return ch.u;
}

MotorVector ActivationFilter::Filter(const MotorVector& x, Micros t) {
  if (!enabled()) return x;
  if (!started_ || t <= last_us_ || t - last_us_ > kResetGapUs) {
    for (int c = 0; c < kNumControls; ++c) {
      Channel& ch = ch_[c];
      ch = Channel{};
      ch.u = static_cast<double>(x[c]) / Range(c);
      ch.p00 = kalman_[c].r;
      ch.p11 = 1.0;
    }
    started_ = true;
    last_us_ = t;
    return ClampToRange(x);
  }
  const double dt = static_cast<double>(t - last_us_) * 1e-6;
  last_us_ = t;
  MotorVector y;
  for (int c = 0; c < kNumControls; ++c) {
    const double range = Range(c);
    const double u = static_cast<double>(x[c]) / range;
    const double out = options_.kind == FilterKind::kOneEuro
                           ? OneEuroStep(ch_[c], euro_[c], u, dt)
                           : KalmanStep(ch_[c], kalman_[c], u, dt);
    y[c] = static_cast<float>(out * range);
  }
  return ClampToRange(y);
}

}  // namespace mimic
