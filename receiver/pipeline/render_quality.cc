#include "receiver/pipeline/render_quality.h"

#include <algorithm>
#include <cstdio>

namespace mimic {

std::string DescribeRenderLevel(const RenderLevel& l) {
  const char* size = l.scale >= 1.0    ? "full size"
                     : l.scale >= 0.75 ? "3/4 size"
                     : l.scale >= 0.5  ? "1/2 size"
                                       : "3/8 size";
  char text[64];
  if (l.samples > 1) {
    std::snprintf(text, sizeof text, "%dx MSAA, %s", l.samples, size);
  } else {
    std::snprintf(text, sizeof text, "1 sample, %s", size);
  }
  return text;
}

RenderQuality::RenderQuality(int samples) {
  for (int s = std::max(1, samples); s > 1; s /= 2) levels_.push_back({s, 1.0});
  for (double scale : {1.0, 0.75, 0.5, 0.375}) levels_.push_back({1, scale});
  window_.reserve(kWindow);
}

bool RenderQuality::Observe(Micros render_us, Micros period_us, Micros now) {
  if (period_us <= 0) return false;
  if (last_up_at_ >= 0 && now - last_up_at_ >= kProbeUs) {  // the step up held
    up_hold_us_ = kHoldUs;
    last_up_at_ = -1;
  }
  window_.push_back(render_us);
  if (static_cast<int>(window_.size()) < kWindow || now < hold_until_) {
    if (static_cast<int>(window_.size()) > kWindow) window_.erase(window_.begin());
    return false;
  }
  std::vector<Micros> sorted = window_;
  std::nth_element(sorted.begin(), sorted.begin() + kWindow / 2, sorted.end());
  const double median = static_cast<double>(sorted[kWindow / 2]);
  window_.erase(window_.begin());
  int next = index_;
  if (median > kBehind * period_us && index_ + 1 < static_cast<int>(levels_.size())) {
    next = index_ + 1;
    ++steps_down_;
    if (last_up_at_ >= 0) up_hold_us_ = std::min(2 * up_hold_us_, kMaxUpHoldUs);  // it failed
    last_up_at_ = -1;
    up_allowed_at_ = now + up_hold_us_;
  } else if (index_ > 0 && now >= up_allowed_at_) {
    auto cost = [](const RenderLevel& l) { return l.samples * l.scale * l.scale; };
    const double predicted = median * cost(levels_[index_ - 1]) / cost(levels_[index_]);
    if (predicted < kHeadroom * period_us) {
      next = index_ - 1;
      ++steps_up_;
      last_up_at_ = now;
    }
  }
  if (next == index_) return false;
  index_ = next;
  median_us_ = static_cast<Micros>(median);
  window_.clear();
  hold_until_ = now + kHoldUs;
  return true;
}

}  // namespace mimic
