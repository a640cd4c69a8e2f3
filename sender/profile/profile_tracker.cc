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

}  // namespace mimic
