#include "sender/calib/face_crop.h"

#include <algorithm>
#include <cmath>

#include "sender/observe/landmark_detector.h"
#include "sender/track/tracker.h"

namespace mimic {

namespace {

using Networks = std::array<const CorrelationNetwork*, kNumFaceRegions>;

Networks NetworksOf(const Tracker& tracker) {
  Networks networks{};
  for (int r = 0; r < tracker.num_regions(); ++r) {
    networks[r] = &tracker.network(static_cast<FaceRegion>(r));
  }
  return networks;
}

bool Scored(const Networks& networks, const PerceptualState& state, int r) {
  return networks[r] != nullptr && networks[r]->num_views() > 0 && state.x[r].size() > 0;
}

// Each scored region's transform in the crop's coordinates.
void PlaceRegions(const PerceptualState& state, const Networks& networks, FaceCrop* crop) {
  for (int r = 0; r < kNumFaceRegions; ++r) {
    if (!Scored(networks, state, r)) continue;
    RegionTransform t = state.regions[r].transform;
    t.tx -= static_cast<float>(crop->origin.x);
    t.ty -= static_cast<float>(crop->origin.y);
    crop->where[r] = t;
    crop->valid[r] = true;
  }
}

}  // namespace

FaceCrop CropAroundRegions(const cv::Mat& grey, const PerceptualState& state,
                           const Tracker& tracker) {
  if (!tracker.initialized()) return {};
  return CropAroundRegions(grey, state, NetworksOf(tracker));
}

FaceCrop CropAlreadyCut(const cv::Mat& crop_grey, cv::Point origin, const PerceptualState& state,
                        const Tracker& tracker) {
  FaceCrop crop;
  crop.grey = crop_grey;
  crop.origin = origin;
  if (tracker.initialized()) PlaceRegions(state, NetworksOf(tracker), &crop);
  return crop;
}

FaceCrop CropAroundRegions(const cv::Mat& grey, const PerceptualState& state,
                           const std::array<const CorrelationNetwork*, kNumFaceRegions>& networks) {
  FaceCrop crop;
  if (!state.face_found || grey.empty()) return crop;
  int levels = 1;
  float x0 = 1e9f, y0 = 1e9f, x1 = -1e9f, y1 = -1e9f;
  bool any = false;
  for (int r = 0; r < kNumFaceRegions; ++r) {
    if (!Scored(networks, state, r)) continue;
    const CorrelationNetwork& net = *networks[r];
    levels = std::max(levels, net.levels_needed());
    const RegionTransform& t = state.regions[r].transform;
    // Half the window's diagonal covers any roll, and the unit nearest the
    // transform's scale is within half a lattice step of it.
    const cv::Size w = net.config().window;
    const float half = 0.55f * t.scale * std::hypot(static_cast<float>(w.width),
                                                   static_cast<float>(w.height));
    x0 = std::min(x0, t.tx - half);
    x1 = std::max(x1, t.tx + half);
    y0 = std::min(y0, t.ty - half);
    y1 = std::max(y1, t.ty + half);
    any = true;
  }
  if (!any) return crop;
  const int align = 1 << levels;
  // The pyramid's 5-tap filters reach two pixels further a level.
  const float margin = 2.0f * align;
  auto down = [&](float v) { return static_cast<int>(std::floor(v / align)) * align; };
  auto up = [&](float v) { return static_cast<int>(std::ceil(v / align)) * align; };
  const int cx0 = std::max(0, down(x0 - margin)), cy0 = std::max(0, down(y0 - margin));
  const int cx1 = std::min(grey.cols, up(x1 + margin)), cy1 = std::min(grey.rows, up(y1 + margin));
  if (cx1 - cx0 < 16 || cy1 - cy0 < 16) return crop;
  crop.origin = {cx0, cy0};
  crop.grey = grey(cv::Rect(cx0, cy0, cx1 - cx0, cy1 - cy0)).clone();
  PlaceRegions(state, networks, &crop);
  return crop;
}

std::optional<Landmarks> DetectInCrop(LandmarkDetector& detector, const FaceCrop& crop) {
  if (crop.grey.empty()) return std::nullopt;
  std::optional<Landmarks> found = detector.Detect(crop.grey);
  if (!found) return found;
  const Eigen::Vector2f shift(static_cast<float>(crop.origin.x), static_cast<float>(crop.origin.y));
  for (auto& p : found->p) p += shift;
  found->box_x += shift.x();
  found->box_y += shift.y();
  return found;
}

}  // namespace mimic
