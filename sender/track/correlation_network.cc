#include "sender/track/correlation_network.h"

#include <memory>

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "common/base/status.h"

namespace mimic {
namespace {

// Views scored in one ScoreShared call (a stack buffer's size).
constexpr size_t kMaxShared = 32;

// A 2x3 matrix taking canonical window points to level-0 image points.
cv::Matx23f CanonicalToImage(const RegionTransform& t, cv::Size window) {
  const float c = std::cos(t.roll) * t.scale, s = std::sin(t.roll) * t.scale;
  const float ux = 0.5f * (window.width - 1), uy = 0.5f * (window.height - 1);
  return cv::Matx23f(c, -s, t.tx - (c * ux - s * uy), s, c, t.ty - (s * ux + c * uy));
}

// Offset of the vertex of a parabola through (-1, a), (0, b), (1, c).
float ParabolaPeak(float a, float b, float c) {
  const float d = a - 2.0f * b + c;
  if (!(d < 0.0f)) return 0.0f;
  return std::clamp(0.5f * (a - c) / d, -0.5f, 0.5f);
}

// 1 inside the ellipse of semi-axes (ex, ey) x the window's half size,
// falling linearly to 0 over one pixel outside it.
cv::Mat EllipseMask(cv::Size window, float ex, float ey) {
  const float cx = 0.5f * (window.width - 1), cy = 0.5f * (window.height - 1);
  const float ax = ex * 0.5f * window.width, ay = ey * 0.5f * window.height;
  cv::Mat mask(window, CV_32F);
  for (int y = 0; y < window.height; ++y) {
    for (int x = 0; x < window.width; ++x) {
      const float dx = (x - cx) / ax, dy = (y - cy) / ay;
      const float r = std::sqrt(dx * dx + dy * dy);
      // Distance outside the ellipse in pixels, approximately (r - 1) times
      // the semi-axis along this direction.
      const float out = (r - 1.0f) * std::min(ax, ay);
      mask.at<float>(y, x) = std::clamp(1.0f - out, 0.0f, 1.0f);
    }
  }
  return mask;
}

}  // namespace

// One pyramid level as the search scores it, at the whole image's
// positions: the pyramid may hold only part of the image. A unit that fits
// the image but not the part held is not scored (-1, as outside the image)
// and marks the search clipped, so its caller can search the whole frame.
class CorrelationNetwork::Level {
 public:
  Level(const ImagePyramid& pyramid, int level, bool* clipped)
      : pixels_(pyramid.level(level)),
        origin_(pyramid.origin(level)),
        image_(pyramid.image_size(level)),
        clipped_(clipped) {}

  const cv::Mat& pixels() const { return pixels_; }
  cv::Point origin() const { return origin_; }
  cv::Size image() const { return image_; }
  void MarkClipped() const { *clipped_ = true; }

  float Score(const UnitTemplate& u, int x, int y) const {
    if (!Held(u, x, y, u.valid)) return -1.0f;
    return mimic::Score(u, pixels_, x - origin_.x, y - origin_.y);
  }
  float ScoreFast(const UnitTemplate& u, int x, int y) const {
    if (!Held(u, x, y, u.sum_w > 0.0f)) return -1.0f;
    return mimic::ScoreFast(u, pixels_, x - origin_.x, y - origin_.y);
  }
  void ScoreShared(const UnitTemplate* const* units, int n, int x, int y, float* out) const {
    if (!Held(*units[0], x, y, units[0]->sum_w > 0.0f)) {
      std::fill(out, out + n, -1.0f);
      return;
    }
    mimic::ScoreShared(units, n, pixels_, x - origin_.x, y - origin_.y, out);
  }

 private:
  // False (and the search clipped) when a unit that would be scored fits
  // the image at (x, y) but not the part held; true otherwise (ncc.h then
  // tells inside from outside the image).
  bool Held(const UnitTemplate& u, int x, int y, bool scored) const {
    if (UnitFits(u, pixels_, x - origin_.x, y - origin_.y)) return true;
    const bool in_image = x - u.cx >= 0 && y - u.cy >= 0 && x - u.cx + u.width <= image_.width &&
                          y - u.cy + u.height <= image_.height;
    if (!in_image || !scored) return true;
    *clipped_ = true;
    return false;
  }

  const cv::Mat& pixels_;
  cv::Point origin_;
  cv::Size image_;
  bool* clipped_;
};

CorrelationNetwork::CorrelationNetwork(const NetworkConfig& config) : config_(config) {
  MIMIC_CHECK(config_.window.width >= 3 && config_.window.height >= 3);
  MIMIC_CHECK(config_.num_scales >= 1 && config_.num_rolls >= 1);
  const int longer = std::max(config_.window.width, config_.window.height);
  while ((longer >> fine_level_) > config_.max_template_dim) ++fine_level_;
  for (int k = 0; k < config_.num_scales; ++k) {
    scales_.push_back(std::pow(config_.scale_step, k - 0.5f * (config_.num_scales - 1)));
  }
  for (int k = 0; k < config_.num_rolls; ++k) {
    rolls_.push_back(config_.roll_step * (k - 0.5f * (config_.num_rolls - 1)));
  }
}

int CorrelationNetwork::NearestScale(float s) const {
  int best = 0;
  for (int k = 1; k < config_.num_scales; ++k) {
    if (std::abs(std::log(scales_[k] / s)) < std::abs(std::log(scales_[best] / s))) best = k;
  }
  return best;
}

int CorrelationNetwork::NearestRoll(float r) const {
  int best = 0;
  for (int k = 1; k < config_.num_rolls; ++k) {
    if (std::abs(rolls_[k] - r) < std::abs(rolls_[best] - r)) best = k;
  }
  return best;
}

bool CorrelationNetwork::Holds(const ImagePyramid& pyramid, const RegionTransform& where,
                               float margin) const {
  if (pyramid.whole()) return true;
  if (pyramid.level(0).empty()) return false;
  const cv::Matx23f m = CanonicalToImage(where, config_.window);
  float x0 = 1e30f, y0 = 1e30f, x1 = -1e30f, y1 = -1e30f;
  for (const float ux : {0.0f, static_cast<float>(config_.window.width - 1)}) {
    for (const float uy : {0.0f, static_cast<float>(config_.window.height - 1)}) {
      const float x = m(0, 0) * ux + m(0, 1) * uy + m(0, 2);
      const float y = m(1, 0) * ux + m(1, 1) * uy + m(1, 2);
      x0 = std::min(x0, x);
      x1 = std::max(x1, x);
      y0 = std::min(y0, y);
      y1 = std::max(y1, y);
    }
  }
  // Bilinear reads reach the next pixel; beyond the image's own edges the
  // cut replicates them, as a whole frame's would.
  const cv::Point o = pyramid.origin(0);
  const cv::Size held = pyramid.level(0).size(), image = pyramid.image_size(0);
  const bool left = o.x == 0 || x0 - margin - 1.0f >= o.x;
  const bool top = o.y == 0 || y0 - margin - 1.0f >= o.y;
  const bool right = o.x + held.width == image.width || x1 + margin + 1.0f <= o.x + held.width - 1;
  const bool bottom =
      o.y + held.height == image.height || y1 + margin + 1.0f <= o.y + held.height - 1;
  return left && top && right && bottom;
}

cv::Mat CorrelationNetwork::Cut(const ImagePyramid& pyramid, const RegionTransform& where) const {
  MIMIC_CHECK(Holds(pyramid, where, 0.0f));
  cv::Matx23f m = CanonicalToImage(where, config_.window);
  m(0, 2) -= static_cast<float>(pyramid.origin(0).x);
  m(1, 2) -= static_cast<float>(pyramid.origin(0).y);
  cv::Mat out;
  cv::warpAffine(pyramid.level(0), out, m, config_.window, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                 cv::BORDER_REPLICATE);
  return out;
}

std::vector<cv::Mat> CorrelationNetwork::CanonicalLevels(const View& view) const {
  std::vector<cv::Mat> canon{view.image()};
  for (int l = 1; l <= fine_level_ + 1; ++l) {
    cv::Mat down;
    cv::pyrDown(canon.back(), down);
    canon.push_back(down);
  }
  return canon;
}

void CorrelationNetwork::WarpUnit(const std::vector<cv::Mat>& canon, const cv::Mat& weights0,
                                  int pass, int si, int ri, cv::Mat* image, cv::Mat* weight) const {
  const cv::Size win = config_.window;
  const float ux = 0.5f * (win.width - 1), uy = 0.5f * (win.height - 1);
  const int level = fine_level_ + pass;
  const float f = static_cast<float>(1 << level);
  const float s = scales_[si], c = std::cos(rolls_[ri]), sn = std::sin(rolls_[ri]);
  const float hx = (std::abs(c) * win.width + std::abs(sn) * win.height) * 0.5f * s / f;
  const float hy = (std::abs(sn) * win.width + std::abs(c) * win.height) * 0.5f * s / f;
  const int bw = 2 * static_cast<int>(std::ceil(hx)) + 1;
  const int bh = 2 * static_cast<int>(std::ceil(hy)) + 1;
  const int cbx = (bw - 1) / 2, cby = (bh - 1) / 2;
  cv::Mat map_x(bh, bw, CV_32F), map_y(bh, bw, CV_32F), map0_x(bh, bw, CV_32F),
      map0_y(bh, bw, CV_32F), mask(bh, bw, CV_32F);
  for (int y = 0; y < bh; ++y) {
    for (int x = 0; x < bw; ++x) {
      // u0 = c + R(-roll) * 2^level (q - cb) / s, in level-0 canonical pixels.
      const float qx = (x - cbx) * f / s, qy = (y - cby) * f / s;
      const float u0x = ux + c * qx + sn * qy, u0y = uy - sn * qx + c * qy;
      map0_x.at<float>(y, x) = u0x;
      map0_y.at<float>(y, x) = u0y;
      map_x.at<float>(y, x) = u0x / f;
      map_y.at<float>(y, x) = u0y / f;
      const bool inside =
          u0x >= -0.5f && u0x <= win.width - 0.5f && u0y >= -0.5f && u0y <= win.height - 0.5f;
      mask.at<float>(y, x) = inside ? 1.0f : 0.0f;
    }
  }
  cv::remap(canon[level], *image, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  if (weight == nullptr) return;
  cv::remap(weights0, *weight, map0_x, map0_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  *weight = weight->mul(mask);
}

CorrelationNetwork::Units CorrelationNetwork::BuildUnits(const View& view) const {
  cv::Mat weights0 = view.Weights(config_.stats_s0, config_.stats_min_count);
  if (config_.ellipse_x > 0.0f && config_.ellipse_y > 0.0f) {
    weights0 = weights0.mul(EllipseMask(config_.window, config_.ellipse_x, config_.ellipse_y));
  }
  // Canonical image at each level the units use, halved like the frame.
  const std::vector<cv::Mat> canon = CanonicalLevels(view);
  Units units;
  int index = 0;
  for (int pass = 0; pass < 2; ++pass) {
    for (int si = 0; si < config_.num_scales; ++si) {
      for (int ri = 0; ri < config_.num_rolls; ++ri, ++index) {
        cv::Mat image, weight;
        WarpUnit(canon, weights0, pass, si, ri, &image, &weight);
        UnitTemplate unit = MakeUnitTemplate(image, weight);
        // Views weighted alike (the usual case) keep one copy of the weights.
        const int at = index % (config_.num_scales * config_.num_rolls);
        for (const auto& other : units_) {
          if (other && ShareWeights(pass == 0 ? other->fine[at] : other->coarse[at], &unit)) break;
        }
        (pass == 0 ? units.fine : units.coarse).push_back(std::move(unit));
      }
    }
  }
  return units;
}

CorrelationNetwork::DenseUnits CorrelationNetwork::BuildDenseUnits() const {
  DenseUnits dense;
  const cv::Mat none;
  for (const View& view : views_) {
    const std::vector<cv::Mat> canon = CanonicalLevels(view);
    std::vector<cv::Mat>& images = dense.fine.emplace_back();
    for (int si = 0; si < config_.num_scales; ++si) {
      for (int ri = 0; ri < config_.num_rolls; ++ri) {
        WarpUnit(canon, none, 0, si, ri, &images.emplace_back(), nullptr);
      }
    }
  }
  return dense;
}

cv::Point2f CorrelationNetwork::ToImage(const RegionTransform& t, cv::Point2f canonical) const {
  const float c = std::cos(t.roll) * t.scale, s = std::sin(t.roll) * t.scale;
  return cv::Point2f(c * canonical.x - s * canonical.y, s * canonical.x + c * canonical.y);
}

int CorrelationNetwork::AddView(const ImagePyramid& pyramid, const RegionTransform& where) {
  // Cut centred on a fine-level pixel so the view's units line up with the
  // pixels they are scored at (a half-pixel slip costs several hundredths
  // of correlation on sharp edges); remember the slip in canonical pixels
  // so reported transforms still refer to the window asked for.
  const float f = static_cast<float>(1 << fine_level_);
  RegionTransform aligned = where;
  aligned.tx = std::round(where.tx / f) * f;
  aligned.ty = std::round(where.ty / f) * f;
  const float dx = aligned.tx - where.tx, dy = aligned.ty - where.ty;
  const float c = std::cos(where.roll) / where.scale, sn = std::sin(where.roll) / where.scale;
  anchors_.emplace_back(c * dx + sn * dy, -sn * dx + c * dy);
  views_.emplace_back(Cut(pyramid, aligned));
  units_.push_back(std::make_shared<const Units>(BuildUnits(views_.back())));
  GroupUnits();
  return num_views() - 1;
}

int CorrelationNetwork::AddStoredView(View view, cv::Point2f anchor) {
  MIMIC_CHECK(view.size() == config_.window);
  MIMIC_CHECK(std::isfinite(anchor.x) && std::isfinite(anchor.y));
  anchors_.push_back(anchor);
  views_.push_back(std::move(view));
  units_.push_back(std::make_shared<const Units>(BuildUnits(views_.back())));
  GroupUnits();
  return num_views() - 1;
}

void CorrelationNetwork::Accumulate(int view, const ImagePyramid& pyramid,
                                    const RegionTransform& where) {
  MIMIC_CHECK(view >= 0 && view < num_views());
  RegionTransform at = where;
  const cv::Point2f d = ToImage(where, anchors_[view]);
  at.tx += d.x;
  at.ty += d.y;
  views_[view].Accumulate(Cut(pyramid, at));
}

void CorrelationNetwork::RebuildUnits() {
  for (size_t i = 0; i < views_.size(); ++i) {
    units_[i] = std::make_shared<const Units>(BuildUnits(views_[i]));
  }
  GroupUnits();
}

void CorrelationNetwork::GroupUnits() {
  const int n_units = config_.num_scales * config_.num_rolls;
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::vector<Group>>& level = groups_[pass];
    level.assign(n_units, {});
    for (int unit = 0; unit < n_units; ++unit) {
      for (int v = 0; v < num_views(); ++v) {
        const UnitTemplate& u = pass == 0 ? units_[v]->fine[unit] : units_[v]->coarse[unit];
        auto same = std::find_if(level[unit].begin(), level[unit].end(),
                                 [&](const Group& g) { return SameWeights(*g.units[0], u); });
        if (same == level[unit].end()) same = level[unit].insert(level[unit].end(), Group{});
        same->views.push_back(v);
        same->units.push_back(&u);
      }
    }
  }
}

template <bool kBatched>
void CorrelationNetwork::Climb(const Level& level, int view, int unit, int* x, int* y, float* score,
                               int* evaluations) const {
  const UnitTemplate& u = units_[view]->fine[unit];
  constexpr int kMaxSteps = 12;
  // The 3x3 neighbourhood's scores, NaN where not yet scored: after a step
  // the positions it shares with the previous one are known (the same
  // unit at the same pixel scores the same).
  constexpr float kUnknown = std::numeric_limits<float>::quiet_NaN();
  float known[3][3];
  for (auto& row : known) std::fill(row, row + 3, kUnknown);
  known[1][1] = *score;
  for (int step = 0; step < kMaxSteps; ++step) {
    int bx = *x, by = *y;
    float best = *score;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        float& m = known[dy + 1][dx + 1];
        if (!kBatched || std::isnan(m)) {
          m = kBatched ? level.ScoreFast(u, *x + dx, *y + dy) : level.Score(u, *x + dx, *y + dy);
          ++*evaluations;
        }
        if (m > best) {
          best = m;
          bx = *x + dx;
          by = *y + dy;
        }
      }
    }
    if (bx == *x && by == *y) return;
    const int sx = bx - *x, sy = by - *y;
    float moved[3][3];
    for (int j = 0; j < 3; ++j) {
      for (int i = 0; i < 3; ++i) {
        const int oj = j + sy, oi = i + sx;
        moved[j][i] = oj >= 0 && oj < 3 && oi >= 0 && oi < 3 ? known[oj][oi] : kUnknown;
      }
    }
    std::copy(&moved[0][0], &moved[0][0] + 9, &known[0][0]);
    *x = bx;
    *y = by;
    *score = best;
  }
}

template <bool kBatched>
void CorrelationNetwork::Finish(const Level& level, int unit, int x, int y,
                                NetworkResult* r) const {
  r->x.resize(num_views());
  r->best_view = -1;
  r->best_score = -1.0f;
  if (kBatched) {
    for (const Group& g : groups_[0][unit]) {
      float out[kMaxShared];
      for (size_t i = 0; i < g.units.size(); i += kMaxShared) {
        const int n = static_cast<int>(std::min<size_t>(kMaxShared, g.units.size() - i));
        level.ScoreShared(g.units.data() + i, n, x, y, out);
        for (int k = 0; k < n; ++k) r->x[g.views[i + k]] = out[k];
      }
    }
  }
  for (int v = 0; v < num_views(); ++v) {
    if (!kBatched) r->x[v] = level.Score(units_[v]->fine[unit], x, y);
    ++r->evaluations;
    if (r->x[v] > r->best_score) {
      r->best_score = r->x[v];
      r->best_view = v;
    }
  }
  const int si = unit / config_.num_rolls, ri = unit % config_.num_rolls;
  r->scale_index = si;
  r->roll_index = ri;
  // Sub-pixel position from parabolas through the best view's scores
  // around the peak; for the full face also a sub-unit roll through its
  // scores at the neighbouring roll units (search_pose networks only: the
  // parts take their pose from the face). The lattice's 4 degrees are
  // coarser than a talking head's rolls, which streamed as steps. Scale
  // stays on its units: a turning head reads narrower, and a sub-unit scale
  // carried that into the part windows (franck's yaw read-out 0.87 -> 0.69).
  float ox = 0.0f, oy = 0.0f, oroll = 0.0f;
  if (r->best_view >= 0) {
    const Units& units = *units_[r->best_view];
    auto score = [&](int at_unit, int px, int py) {
      ++r->evaluations;
      const UnitTemplate& u = units.fine[at_unit];
      return kBatched ? level.ScoreFast(u, px, py) : level.Score(u, px, py);
    };
    const float c = r->best_score;
    const float l = score(unit, x - 1, y), rr = score(unit, x + 1, y);
    const float t = score(unit, x, y - 1), b = score(unit, x, y + 1);
    if (l > -1.0f && rr > -1.0f) ox = ParabolaPeak(l, c, rr);
    if (t > -1.0f && b > -1.0f) oy = ParabolaPeak(t, c, b);
    if (config_.search_pose && ri > 0 && ri + 1 < config_.num_rolls) {
      const float lo = score(UnitIndex(si, ri - 1), x, y), hi = score(UnitIndex(si, ri + 1), x, y);
      if (lo > -1.0f && hi > -1.0f) oroll = ParabolaPeak(lo, c, hi);
    }
  }
  const float f = static_cast<float>(1 << fine_level_);
  r->transform.scale = scales_[si];
  r->transform.roll = rolls_[ri] + oroll * config_.roll_step;
  const cv::Point2f d =
      r->best_view >= 0 ? ToImage(r->transform, anchors_[r->best_view]) : cv::Point2f(0, 0);
  r->transform.tx = (x + ox) * f - d.x;
  r->transform.ty = (y + oy) * f - d.y;
  r->valid = r->best_view >= 0 && r->best_score > -1.0f;
}

NetworkResult CorrelationNetwork::Search(const ImagePyramid& pyramid, const RegionTransform& prior,
                                         float radius) const {
  return SearchImpl<true>(pyramid, prior, radius);
}

NetworkResult CorrelationNetwork::SearchUnbatched(const ImagePyramid& pyramid,
                                                  const RegionTransform& prior,
                                                  float radius) const {
  return SearchImpl<false>(pyramid, prior, radius);
}

template <bool kBatched>
NetworkResult CorrelationNetwork::SearchImpl(const ImagePyramid& pyramid,
                                             const RegionTransform& prior, float radius) const {
  NetworkResult r;
  if (views_.empty() || pyramid.num_levels() < levels_needed()) return r;
  int si = NearestScale(prior.scale), ri = NearestRoll(prior.roll);
  int unit = UnitIndex(si, ri);

  // 1. Coarse: every view, every position within the radius.
  const int cl = coarse_level();
  const Level coarse(pyramid, cl, &r.clipped);
  const float fc = static_cast<float>(1 << cl);
  const int cx0 = static_cast<int>(std::lround(prior.tx / fc));
  const int cy0 = static_cast<int>(std::lround(prior.ty / fc));
  const int rc = std::max(1, static_cast<int>(std::ceil(radius / fc)));
  int best_view = -1, bx = cx0, by = cy0;
  float best = -1.0f;
  if (kBatched) {
    // Position by position, all views at once; the winner is the one the
    // view-by-view scan below picks: the highest score, ties to the lowest
    // view, then the first position.
    float out[kMaxShared];
    for (int dy = -rc; dy <= rc; ++dy) {
      for (int dx = -rc; dx <= rc; ++dx) {
        for (const Group& g : groups_[1][unit]) {
          for (size_t i = 0; i < g.units.size(); i += kMaxShared) {
            const int n = static_cast<int>(std::min<size_t>(kMaxShared, g.units.size() - i));
            coarse.ScoreShared(g.units.data() + i, n, cx0 + dx, cy0 + dy, out);
            r.evaluations += n;
            for (int k = 0; k < n; ++k) {
              const int v = g.views[i + k];
              if (out[k] > best || (out[k] == best && v < best_view)) {
                best = out[k];
                best_view = v;
                bx = cx0 + dx;
                by = cy0 + dy;
              }
            }
          }
        }
      }
    }
  } else {
    for (int v = 0; v < num_views(); ++v) {
      const UnitTemplate& u = units_[v]->coarse[unit];
      for (int dy = -rc; dy <= rc; ++dy) {
        for (int dx = -rc; dx <= rc; ++dx) {
          const float m = coarse.Score(u, cx0 + dx, cy0 + dy);
          ++r.evaluations;
          if (m > best) {
            best = m;
            best_view = v;
            bx = cx0 + dx;
            by = cy0 + dy;
          }
        }
      }
    }
  }
  if (best_view < 0) return r;

  // 2. Fine translation climb from the coarse peak.
  const Level fine(pyramid, fine_level_, &r.clipped);
  auto score_at = [&](const UnitTemplate& u, int px, int py) {
    ++r.evaluations;
    return kBatched ? fine.ScoreFast(u, px, py) : fine.Score(u, px, py);
  };
  int x = bx * 2, y = by * 2;
  float score = score_at(units_[best_view]->fine[unit], x, y);
  Climb<kBatched>(fine, best_view, unit, &x, &y, &score, &r.evaluations);

  for (int round = 0; round < 2; ++round) {
    // 3. Scale and roll: move to a neighbouring unit while one scores higher.
    if (config_.search_pose) {
      constexpr int kMaxPoseSteps = 6;
      for (int step = 0; step < kMaxPoseSteps; ++step) {
        int best_unit = unit, nx = x, ny = y;
        float best_pose = score;
        const int moves[4][2] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
        for (const auto& m : moves) {
          const int s2 = si + m[0], r2 = ri + m[1];
          if (s2 < 0 || s2 >= config_.num_scales || r2 < 0 || r2 >= config_.num_rolls) continue;
          const int u2 = UnitIndex(s2, r2);
          int x2 = x, y2 = y;
          float m2 = score_at(units_[best_view]->fine[u2], x2, y2);
          Climb<kBatched>(fine, best_view, u2, &x2, &y2, &m2, &r.evaluations);
          if (m2 > best_pose) {
            best_pose = m2;
            best_unit = u2;
            nx = x2;
            ny = y2;
          }
        }
        if (best_unit == unit) break;
        unit = best_unit;
        si = unit / config_.num_rolls;
        ri = unit % config_.num_rolls;
        x = nx;
        y = ny;
        score = best_pose;
      }
    }
    // 4. The ensemble at the selected transformation.
    Finish<kBatched>(fine, unit, x, y, &r);
    if (r.best_view == best_view || r.best_view < 0) break;
    best_view = r.best_view;
    score = r.best_score;
    Climb<kBatched>(fine, best_view, unit, &x, &y, &score, &r.evaluations);
  }
  if (r.best_view != best_view) Finish<kBatched>(fine, unit, x, y, &r);
  return r;
}

NetworkResult CorrelationNetwork::ScoresAt(const ImagePyramid& pyramid,
                                           const RegionTransform& at) const {
  NetworkResult r;
  if (views_.empty() || pyramid.num_levels() < levels_needed()) return r;
  const int unit = UnitIndex(NearestScale(at.scale), NearestRoll(at.roll));
  const float f = static_cast<float>(1 << fine_level_);
  const Level fine(pyramid, fine_level_, &r.clipped);
  Finish<true>(fine, unit, static_cast<int>(std::lround(at.tx / f)),
               static_cast<int>(std::lround(at.ty / f)), &r);
  return r;
}

NetworkResult CorrelationNetwork::SearchBruteForce(const ImagePyramid& pyramid,
                                                   const DenseUnits& dense,
                                                   const RegionTransform& prior,
                                                   float radius) const {
  NetworkResult r;
  if (views_.empty() || pyramid.num_levels() < levels_needed()) return r;
  MIMIC_CHECK(static_cast<int>(dense.fine.size()) == num_views());
  const Level level(pyramid, fine_level_, &r.clipped);
  const cv::Mat& fine = level.pixels();
  const cv::Point o = level.origin();
  const cv::Size image = level.image();
  const float f = static_cast<float>(1 << fine_level_);
  const int x0 = static_cast<int>(std::lround(prior.tx / f));
  const int y0 = static_cast<int>(std::lround(prior.ty / f));
  const int rf = std::max(1, static_cast<int>(std::ceil(radius / f)));
  float best = -2.0f;
  int best_unit = -1, bx = 0, by = 0;
  cv::Mat result;
  for (int v = 0; v < num_views(); ++v) {
    for (int unit = 0; unit < config_.num_scales * config_.num_rolls; ++unit) {
      const cv::Mat& tmpl = dense.fine[v][unit];
      const int cbx = (tmpl.cols - 1) / 2, cby = (tmpl.rows - 1) / 2;
      // Window of centres [x0 - rf, x0 + rf] clipped so the template fits
      // the part held (image positions).
      const int lx = std::max(x0 - rf, o.x + cbx);
      const int hx = std::min(x0 + rf, o.x + fine.cols - tmpl.cols + cbx);
      const int ly = std::max(y0 - rf, o.y + cby);
      const int hy = std::min(y0 + rf, o.y + fine.rows - tmpl.rows + cby);
      if (lx != std::max(x0 - rf, cbx) || hx != std::min(x0 + rf, image.width - tmpl.cols + cbx) ||
          ly != std::max(y0 - rf, cby) || hy != std::min(y0 + rf, image.height - tmpl.rows + cby)) {
        level.MarkClipped();
      }
      if (lx > hx || ly > hy) continue;
      const cv::Rect roi(lx - cbx - o.x, ly - cby - o.y, hx - lx + tmpl.cols, hy - ly + tmpl.rows);
      cv::matchTemplate(fine(roi), tmpl, result, cv::TM_CCOEFF_NORMED);
      r.evaluations += result.rows * result.cols;
      double max_value;
      cv::Point at;
      cv::minMaxLoc(result, nullptr, &max_value, nullptr, &at);
      if (std::isfinite(max_value) && max_value > best) {
        best = static_cast<float>(max_value);
        best_unit = unit;
        bx = lx + at.x;
        by = ly + at.y;
      }
    }
  }
  if (best_unit < 0) return r;
  const int evaluations = r.evaluations;
  Finish<false>(level, best_unit, bx, by, &r);
  r.evaluations += evaluations;
  return r;
}

}  // namespace mimic
