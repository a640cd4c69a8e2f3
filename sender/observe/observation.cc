#include "sender/observe/observation.h"

#include <cmath>
#include <limits>

namespace mimic {
namespace {

constexpr float kMinDenominatorPx = 1e-3f;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

float Ratio(float num, float den) { return den < kMinDenominatorPx ? kNaN : num / den; }

float BrowRaise(const Landmarks& l, int first, const Eigen::Vector2f& m,
                const Eigen::Vector2f& n, float iod) {
  float sum = 0;
  for (int i = first; i < first + 5; ++i) sum += (l.p[i] - m).dot(n);
  // Above the eye line is −n, hence the sign.
  return Ratio(-sum / 5, iod);
}

}  // namespace

ObserverSignals Measure(const Landmarks& l) {
  const auto& p = l.p;
  auto dist = [&](int a, int b) { return (p[a] - p[b]).norm(); };
  ObserverSignals s;
  const Eigen::Vector2f eye_line = p[45] - p[36];
  s.iod = eye_line.norm();
  s.mouth_open = Ratio(dist(62, 66), dist(60, 64));
  s.mouth_width = Ratio(dist(48, 54), s.iod);
  s.ear_r = Ratio(dist(37, 41) + dist(38, 40), 2 * dist(36, 39));
  s.ear_l = Ratio(dist(43, 47) + dist(44, 46), 2 * dist(42, 45));
  if (s.iod < kMinDenominatorPx) {
    s.brow_l = s.brow_r = s.roll = s.yaw = s.pitch = kNaN;
    return s;
  }
  const Eigen::Vector2f u = eye_line / s.iod;
  const Eigen::Vector2f n(-u.y(), u.x());
  const Eigen::Vector2f m = 0.5f * (p[36] + p[45]);
  s.brow_r = BrowRaise(l, 17, m, n, s.iod);
  s.brow_l = BrowRaise(l, 22, m, n, s.iod);
  s.roll = std::atan2(u.y(), u.x());
  s.yaw = (p[30] - m).dot(u) / s.iod;
  s.pitch = (p[30] - m).dot(n) / s.iod;
  return s;
}

}  // namespace mimic
