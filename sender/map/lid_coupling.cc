#include "sender/map/lid_coupling.h"

#include <cmath>

namespace mimic {

LidCoupling LidCoupling::FromLabels(const std::vector<MotorVector>& labels) {
  if (static_cast<int>(labels.size()) < kMinFrames) return LidCoupling();
  double sl = 0, sr = 0, sll = 0, srr = 0, slr = 0;
  for (const MotorVector& y : labels) {
    const double l = y[kUpperEyelidL], r = y[kUpperEyelidR];
    sl += l, sr += r, sll += l * l, srr += r * r, slr += l * r;
  }
  const double n = static_cast<double>(labels.size());
  const double vl = sll / n - (sl / n) * (sl / n), vr = srr / n - (sr / n) * (sr / n);
  // Lids that never move say nothing about moving together.
  constexpr double kMinVariance = 1e-4;  // a standard deviation of 0.01
  if (vl < kMinVariance || vr < kMinVariance) return LidCoupling();
  const double corr = (slr / n - (sl / n) * (sr / n)) / std::sqrt(vl * vr);
  return corr >= kTogether ? LidCoupling(kPull) : LidCoupling();
}

void LidCoupling::Apply(MotorVector* y) const {
  if (pull_ <= 0) return;
  float& l = (*y)[kUpperEyelidL];
  float& r = (*y)[kUpperEyelidR];
  const float m = 0.5f * (l + r), keep = 1.0f - pull_;
  l = m + keep * (l - m);
  r = m + keep * (r - m);
}

}  // namespace mimic
