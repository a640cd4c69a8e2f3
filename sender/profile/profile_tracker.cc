#include "sender/profile/profile_tracker.h"

#include <string>

#include "sender/profile/profile_io.h"

namespace mimic {

StatusOr<StoredTracker> StoredTrackerFromProfile(const profile::Profile& p) {
  MIMIC_RETURN_IF_ERROR(ValidateProfile(p));
  if (!(p.face_width_px() > 0)) {
    return InvalidArgument("profile: no face_width_px; it cannot drive a tracker");
  }
  StoredTracker stored;
  stored.face_width_px = p.face_width_px();
  for (const auto& rm : p.regions()) {
    MIMIC_ASSIGN_OR_RETURN(FaceRegion region, FromRegionKind(rm.kind()));
    StoredRegion& out = stored.regions[static_cast<int>(region)];
    if (out.present) {
      return InvalidArgument(std::string("profile: region ") + FaceRegionName(region) +
                             " appears twice");
    }
    out.present = true;
    out.box = {rm.window().center_x(), rm.window().center_y(), rm.window().width(),
               rm.window().height()};
    bool any_variance = false;
    for (const auto& v : rm.views()) any_variance |= v.variance_size() > 0;
    for (const auto& v : rm.views()) {
      // Sizes were checked against the value counts by ValidateProfile.
      const int w = static_cast<int>(v.width()), h = static_cast<int>(v.height());
      cv::Mat image(h, w, CV_32FC1);
      for (int i = 0; i < w * h; ++i) image.at<float>(i / w, i % w) = v.mean(i) - 128.0f;
      out.views.push_back(image);
      out.anchors.emplace_back(v.anchor_x(), v.anchor_y());
      if (any_variance) {
        cv::Mat var;
        if (v.variance_size() > 0) {
          var.create(h, w, CV_32FC1);
          for (int i = 0; i < w * h; ++i) var.at<float>(i / w, i % w) = v.variance(i);
        }
        out.variances.push_back(var);
      }
    }
  }
  return stored;
}

StatusOr<std::unique_ptr<Tracker>> TrackerFromProfile(const profile::Profile& p,
                                                      const TrackerOptions& options) {
  MIMIC_ASSIGN_OR_RETURN(StoredTracker stored, StoredTrackerFromProfile(p));
  StatusOr<std::unique_ptr<Tracker>> t = Tracker::Restore(options, stored);
  if (!t.ok()) return t.status().WithContext("profile");
  return t;
}

void AppendView(const CorrelationNetwork& net, int v, profile::RegionModel* rm) {
  const View& view = net.view(v);
  auto* pv = rm->add_views();
  pv->set_width(static_cast<uint32_t>(view.size().width));
  pv->set_height(static_cast<uint32_t>(view.size().height));
  pv->set_anchor_x(net.anchor(v).x);
  pv->set_anchor_y(net.anchor(v).y);
  const cv::Mat& img = view.image();
  for (int y = 0; y < img.rows; ++y) {
    const float* row = img.ptr<float>(y);
    for (int x = 0; x < img.cols; ++x) pv->add_mean(row[x] + 128.0f);  // pyramid stores grey − 128
  }
  const cv::Mat var = view.Variance();
  if (!var.empty()) {
    for (int y = 0; y < var.rows; ++y) {
      const float* row = var.ptr<float>(y);
      for (int x = 0; x < var.cols; ++x) pv->add_variance(row[x]);
    }
  }
}

void AppendLearnedViews(const Tracker& tracker, profile::Profile* p) {
  if (!tracker.initialized()) return;
  for (auto& rm : *p->mutable_regions()) {
    StatusOr<FaceRegion> region = FromRegionKind(rm.kind());
    if (!region.ok() || static_cast<int>(*region) >= tracker.num_regions()) continue;
    const CorrelationNetwork& net = tracker.network(*region);
    for (int v = rm.views_size(); v < net.num_views() && v < kProfileMaxViewsPerRegion; ++v) {
      AppendView(net, v, &rm);
    }
  }
}

}  // namespace mimic
