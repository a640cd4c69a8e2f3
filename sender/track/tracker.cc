#include "sender/track/tracker.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>

namespace mimic {
namespace {

constexpr int kFace = static_cast<int>(FaceRegion::kFace);
// Brows sit this far (fraction of face width) above the eyes when the eye
// cascade placed the eyes.
constexpr float kBrowAboveEye = 0.14f;
// Clustering cuts a view only while something face-like is still matched:
// a window over the background must not become a view.
constexpr float kLearnMinFaceScore = 0.3f;
// A face is clear of the image's edges while its window grown by this
// factor (twice the 15 % face search radius a frame may move) fits; only
// then is a smaller scale trusted as the face's size (inside_scale_).
constexpr float kInsideMargin = 1.3f;
// The part of the frame the pyramid holds while tracking (SearchRegion)
// allows the regions' units this many lattice scale steps above the face's
// last scale, and climbs this many fine-level pixels beyond the search
// radius; a search that reaches further is repeated on the whole frame.
constexpr int kRegionScaleSteps = 2;
constexpr int kRegionClimbPixels = 4;

int OddAtLeast5(float v) {
  int n = std::max(5, static_cast<int>(std::lround(v)));
  return n | 1;
}

}  // namespace

bool WindowInImage(const RegionTransform& t, cv::Size window, cv::Size image) {
  const float c = std::cos(t.roll) * t.scale, s = std::sin(t.roll) * t.scale;
  const float hx = 0.5f * (window.width - 1), hy = 0.5f * (window.height - 1);
  for (const float ux : {-hx, hx}) {
    for (const float uy : {-hy, hy}) {
      const float x = t.tx + c * ux - s * uy, y = t.ty + s * ux + c * uy;
      if (!(x >= 0 && y >= 0 && x <= image.width - 1 && y <= image.height - 1)) return false;
    }
  }
  return true;
}

StatusOr<cv::Rect> ParseRoi(const std::string& text) {
  int x, y, w, h;
  char tail;
  if (std::sscanf(text.c_str(), "%d,%d,%d,%d%c", &x, &y, &w, &h, &tail) != 4 || w <= 0 ||
      h <= 0) {
    return InvalidArgument("--roi must be X,Y,W,H in pixels with positive W and H, got '" + text +
                           "'");
  }
  return cv::Rect(x, y, w, h);
}

Tracker::Tracker(const TrackerOptions& options, FaceLocator locator)
    : options_(options), locator_(std::move(locator)) {}

StatusOr<std::unique_ptr<Tracker>> Tracker::Create(const TrackerOptions& options) {
  if (!(options.theta > -1.0f && options.theta < 1.0f)) {
    return InvalidArgument("tracker: theta must be in (-1, 1)");
  }
  if (options.lost_frames < 1 || options.max_views < 1) {
    return InvalidArgument("tracker: lost_frames and max_views must be >= 1");
  }
  if (options.roi && (options.roi->width < 16 || options.roi->height < 16)) {
    return InvalidArgument("tracker: --roi must be at least 16x16 pixels");
  }
  MIMIC_ASSIGN_OR_RETURN(FaceLocator locator, FaceLocator::Create(options.cascade_dir));
  return std::unique_ptr<Tracker>(new Tracker(options, std::move(locator)));
}

StatusOr<std::unique_ptr<Tracker>> Tracker::Restore(const TrackerOptions& options,
                                                    const StoredTracker& stored) {
  const float face_w = stored.face_width_px;
  if (!std::isfinite(face_w) || face_w < 16.0f || face_w > 8192.0f) {
    return InvalidArgument("tracker: stored face width " + std::to_string(face_w) +
                           " px is outside 16..8192");
  }
  int present = 0;
  for (const StoredRegion& r : stored.regions) present += r.present ? 1 : 0;
  if (!stored.regions[kFace].present) {
    return InvalidArgument("tracker: the stored state has no face region");
  }
  if (present != 1 && present != kNumFaceRegions) {
    return InvalidArgument("tracker: the stored state has " + std::to_string(present) +
                           " regions; expected the face only or all " +
                           std::to_string(kNumFaceRegions));
  }
  const int window = static_cast<int>(std::lround(face_w));
  for (int r = 0; r < kNumFaceRegions; ++r) {
    const StoredRegion& region = stored.regions[r];
    if (!region.present) continue;
    const std::string where =
        std::string("tracker: stored region ") + FaceRegionName(static_cast<FaceRegion>(r));
    const RegionBox& b = region.box;
    if (!std::isfinite(b.cx) || !std::isfinite(b.cy) || !std::isfinite(b.w) ||
        !std::isfinite(b.h) || !(b.w > 0) || !(b.h > 0)) {
      return InvalidArgument(where + ": window is not finite and positive");
    }
    if (region.views.empty()) return InvalidArgument(where + ": no views");
    if (!region.anchors.empty() && region.anchors.size() != region.views.size()) {
      return InvalidArgument(where + ": " + std::to_string(region.anchors.size()) +
                             " anchors for " + std::to_string(region.views.size()) + " views");
    }
    if (!region.variances.empty() && region.variances.size() != region.views.size()) {
      return InvalidArgument(where + ": " + std::to_string(region.variances.size()) +
                             " variances for " + std::to_string(region.views.size()) + " views");
    }
    // The window in pixels the views must have been cut with (what
    // Initialize() derives from the box and the face width).
    const float want_w = b.w * face_w, want_h = b.h * face_w;
    for (size_t v = 0; v < region.views.size(); ++v) {
      const cv::Mat& view = region.views[v];
      const std::string vw = where + " view " + std::to_string(v);
      if (view.empty() || view.type() != CV_32FC1) {
        return InvalidArgument(vw + ": not a float image");
      }
      if (view.cols < 3 || view.rows < 3 || std::abs(view.cols - want_w) > 0.5f ||
          std::abs(view.rows - want_h) > 0.5f) {
        return InvalidArgument(vw + ": " + std::to_string(view.cols) + "x" +
                               std::to_string(view.rows) + " px does not fit the window " +
                               std::to_string(want_w) + "x" + std::to_string(want_h) + " px");
      }
      if (view.size() != region.views[0].size()) {
        return InvalidArgument(vw + ": size differs from the region's first view");
      }
      if (!cv::checkRange(view)) return InvalidArgument(vw + ": non-finite pixel");
      if (!region.anchors.empty()) {
        // A cut sits within one fine-level pixel of its window; the
        // coarsest fine level a window can have is bounded by its size.
        const cv::Point2f a = region.anchors[v];
        const float limit = static_cast<float>(std::max(view.cols, view.rows));
        if (!std::isfinite(a.x) || !std::isfinite(a.y) || std::abs(a.x) > limit ||
            std::abs(a.y) > limit) {
          return InvalidArgument(vw + ": anchor is not finite or lies outside the view");
        }
      }
      if (!region.variances.empty() && !region.variances[v].empty()) {
        const cv::Mat& var = region.variances[v];
        if (var.type() != CV_32FC1 || var.size() != view.size()) {
          return InvalidArgument(vw + ": variance size differs from the view's");
        }
        if (!cv::checkRange(var, true, nullptr, 0.0, 1e30)) {
          return InvalidArgument(vw + ": variance negative or non-finite");
        }
      }
    }
  }

  TrackerOptions o = options;
  o.learn = false;
  o.parts = present == kNumFaceRegions;
  MIMIC_ASSIGN_OR_RETURN(std::unique_ptr<Tracker> t, Create(o));
  t->face_window_ = cv::Size(window, window);
  for (int r = 0; r < t->num_regions(); ++r) {
    const StoredRegion& region = stored.regions[r];
    t->boxes_[r] = region.box;
    NetworkConfig config = o.lattice;
    config.window = region.views[0].size();
    config.search_pose = r == kFace;
    if (r == kFace) {
      config.ellipse_x = o.face_ellipse_x;
      config.ellipse_y = o.face_ellipse_y;
    }
    t->networks_[r] = std::make_unique<CorrelationNetwork>(config);
    for (size_t v = 0; v < region.views.size(); ++v) {
      cv::Mat var = region.variances.empty() ? cv::Mat() : region.variances[v].clone();
      const cv::Point2f anchor = region.anchors.empty() ? cv::Point2f(0, 0) : region.anchors[v];
      t->networks_[r]->AddStoredView(View::FromStored(region.views[v].clone(), std::move(var)),
                                     anchor);
    }
  }
  for (int r = t->num_regions(); r < kNumFaceRegions; ++r) t->boxes_[r] = o.layout.boxes[r];
  t->initialized_ = true;
  return t;
}

cv::Rect Tracker::SearchRegion(const RegionTransform& face) const {
  const float window = static_cast<float>(face_window_.width);
  const float face_radius = options_.face_search_radius * window * face.scale;
  float x0 = 1e30f, y0 = 1e30f, x1 = -1e30f, y1 = -1e30f;
  for (int r = 0; r < num_regions(); ++r) {
    const CorrelationNetwork& net = *networks_[r];
    const NetworkConfig& c = net.config();
    const float scale = face.scale * std::pow(c.scale_step, static_cast<float>(kRegionScaleSteps));
    // The window's bounding box at any roll up to the lattice's largest
    // either way (the units' rolls are absolute, like their scales); each
    // side is widest at that roll or where it meets the diagonal.
    const float roll = std::abs(0.5f * c.roll_step * (c.num_rolls - 1));
    const float w = static_cast<float>(c.window.width), h = static_cast<float>(c.window.height);
    const float ax = std::min(roll, std::atan2(h, w)), ay = std::min(roll, std::atan2(w, h));
    const float half_x = 0.5f * scale * (w * std::cos(ax) + h * std::sin(ax));
    const float half_y = 0.5f * scale * (w * std::sin(ay) + h * std::cos(ay));
    float reach = face_radius + static_cast<float>(kRegionClimbPixels << net.fine_level());
    if (r != kFace) reach += options_.part_search_radius * window * face.scale;
    const RegionTransform at = r == kFace ? face : PartPrior(static_cast<FaceRegion>(r), face);
    x0 = std::min(x0, at.tx - half_x - reach);
    x1 = std::max(x1, at.tx + half_x + reach);
    y0 = std::min(y0, at.ty - half_y - reach);
    y1 = std::max(y1, at.ty + half_y + reach);
  }
  // Clipped to a generous box first: a transform far outside the image
  // must not overflow the integer rectangle.
  auto clamp = [](float v) { return static_cast<int>(std::clamp(v, -1e6f, 1e6f)); };
  const int ix0 = clamp(std::floor(x0)), iy0 = clamp(std::floor(y0));
  return cv::Rect(ix0, iy0, clamp(std::ceil(x1)) - ix0 + 1, clamp(std::ceil(y1)) - iy0 + 1);
}

RegionTransform Tracker::PartPrior(FaceRegion region, const RegionTransform& face) const {
  const RegionBox& b = boxes_[static_cast<int>(region)];
  const float ox = b.cx * face_window_.width, oy = b.cy * face_window_.width;
  const float c = std::cos(face.roll) * face.scale, s = std::sin(face.roll) * face.scale;
  RegionTransform t = face;
  t.tx = face.tx + c * ox - s * oy;
  t.ty = face.ty + s * ox + c * oy;
  return t;
}

void Tracker::Initialize(const RegionTransform& face, int window,
                         const std::optional<FaceDetection>& detection) {
  face_window_ = cv::Size(window, window);
  boxes_ = options_.layout.boxes;
  if (detection && detection->eyes_found) {
    // Eye centres in the face's canonical frame, as fractions of its width.
    auto canonical = [&](cv::Point2f p) {
      const float dx = p.x - face.tx, dy = p.y - face.ty;
      const float c = std::cos(face.roll), s = std::sin(face.roll);
      return cv::Point2f((c * dx + s * dy) / window, (-s * dx + c * dy) / window);
    };
    const cv::Point2f subject_left = canonical(detection->image_right_eye);
    const cv::Point2f subject_right = canonical(detection->image_left_eye);
    auto place = [&](FaceRegion eye, FaceRegion brow, cv::Point2f at) {
      boxes_[static_cast<int>(eye)].cx = at.x;
      boxes_[static_cast<int>(eye)].cy = at.y;
      boxes_[static_cast<int>(brow)].cx = at.x;
      boxes_[static_cast<int>(brow)].cy = at.y - kBrowAboveEye;
    };
    place(FaceRegion::kLeftEye, FaceRegion::kLeftBrow, subject_left);
    place(FaceRegion::kRightEye, FaceRegion::kRightBrow, subject_right);
  }
  for (int r = 0; r < num_regions(); ++r) {
    NetworkConfig config = options_.lattice;
    config.window = cv::Size(OddAtLeast5(boxes_[r].w * window), OddAtLeast5(boxes_[r].h * window));
    config.search_pose = r == kFace;
    if (r == kFace) {
      config.ellipse_x = options_.face_ellipse_x;
      config.ellipse_y = options_.face_ellipse_y;
    }
    networks_[r] = std::make_unique<CorrelationNetwork>(config);
  }
  initialized_ = true;
}

std::optional<RegionTransform> Tracker::Localize(const cv::Mat& grey, bool first) {
  std::optional<FaceDetection> detection;
  cv::Rect box;
  if (first && options_.roi) {
    box = *options_.roi & cv::Rect(0, 0, grey.cols, grey.rows);
    if (box.width < 16 || box.height < 16) return std::nullopt;
  } else {
    detection = locator_.Locate(grey);
    if (!detection) return std::nullopt;
    box = detection->face;
  }
  RegionTransform t;
  t.tx = box.x + 0.5f * (box.width - 1);
  t.ty = box.y + 0.5f * (box.height - 1);
  t.roll = detection ? detection->roll : 0.0f;
  if (!initialized_) {
    // Square window: the cascade's box is square; an ROI's width rules.
    Initialize(t, box.width, detection);
    t.scale = 1.0f;
  } else {
    t.scale = static_cast<float>(box.width) / face_window_.width;
  }
  return t;
}

void Tracker::Relocalize() {
  tracking_ = false;
  low_score_run_ = 0;
  have_last_.fill(false);
}

void Tracker::ApplyStatistics() {
  for (int r = 0; r < num_regions(); ++r) {
    if (networks_[r]) networks_[r]->RebuildUnits();
  }
}

StatusOr<PerceptualState> Tracker::Process(const Frame& frame) {
  if (frame.grey.empty() || frame.grey.type() != CV_8UC1) {
    return InvalidArgument("tracker: frame " + std::to_string(frame.index) +
                           " is not an 8-bit grey image");
  }
  PerceptualState state;
  state.time = frame.capture_time;
  state.frame_index = frame.index;
  state.image_width = frame.grey.cols;
  state.image_height = frame.grey.rows;

  RegionTransform prior;
  bool reacquired = false;
  if (!tracking_) {
    const bool first = !localized_once_;
    std::optional<RegionTransform> found = Localize(frame.grey, first);
    if (found) localized_once_ = true;
    if (!found) {
      for (int r = 0; r < num_regions() && initialized_; ++r) {
        state.x[r] = Eigen::VectorXf::Zero(networks_[r]->num_views());
      }
      return state;
    }
    prior = *found;
    reacquired = true;
    ++relocalisations_;
  } else {
    prior = last_[kFace];
  }

  int levels = 1, first_level = std::numeric_limits<int>::max();
  for (int r = 0; r < num_regions(); ++r) {
    levels = std::max(levels, networks_[r]->levels_needed());
    first_level = std::min(first_level, networks_[r]->fine_level());
  }
  // Tracking, the searches stay near the face's last place: the pyramid
  // holds that part of the frame only, so a frame costs the face's size.
  // The whole frame when the face was just found (the first views are cut
  // there) and while learning (clustering cuts views where the previous
  // frame left each region).
  if (reacquired || options_.learn || networks_[kFace]->num_views() == 0) {
    pyramid_.Build(frame.grey, levels);
  } else {
    // Levels finer than every network's fine level are only halved, not
    // kept as floats: a large face scores on coarser levels.
    pyramid_.Build(frame.grey, levels, SearchRegion(prior), first_level);
  }

  if (networks_[kFace]->num_views() == 0) {
    // First sighting: every region's first view, cut where it is now.
    networks_[kFace]->AddView(pyramid_, prior);
    for (int r = 1; r < num_regions(); ++r) {
      networks_[r]->AddView(pyramid_, PartPrior(static_cast<FaceRegion>(r), prior));
    }
  }

  const float window = static_cast<float>(face_window_.width);
  std::array<NetworkResult, kNumFaceRegions> results;
  // The face region's search also judges the frame: whether the face lies
  // inside the image, and whether it is face-like enough to cut views
  // from. Learning then clusters views (view_clustering.h).
  bool face_usable = false;
  bool face_in_image = true;
  const ViewClustering clustering({options_.theta, options_.max_views,
                                   options_.accumulate_statistics});
  auto search = [&](int r, const RegionTransform& at, float radius) {
    CorrelationNetwork& net = *networks_[r];
    NetworkResult res = net.Search(pyramid_, at, radius);
    if (res.clipped) {
      // The search went further than the part held: the whole frame gives
      // the result it would have had (and serves the remaining regions).
      pyramid_.Build(frame.grey, levels);
      ++whole_frame_searches_;
      res = net.Search(pyramid_, at, radius);
    }
    if (r == kFace) {
      RegionTransform full = res.transform;
      full.scale = std::max(res.transform.scale, inside_scale_);
      face_in_image = !res.valid || WindowInImage(full, face_window_, frame.grey.size());
      face_usable = res.valid && face_in_image && res.best_score >= kLearnMinFaceScore;
      RegionTransform margin = res.transform;
      margin.scale *= kInsideMargin;
      if (res.valid && WindowInImage(margin, face_window_, frame.grey.size())) {
        inside_scale_ = res.transform.scale;
      }
    }
    if (!options_.learn) return res;
    return clustering.Update(net, pyramid_, at, radius, std::move(res),
                             have_last_[r] ? &last_[r] : nullptr, face_usable);
  };
  results[kFace] = search(kFace, prior, options_.face_search_radius * window * prior.scale);
  const NetworkResult& face = results[kFace];
  for (int r = 1; r < num_regions(); ++r) {
    if (!face.valid) break;
    const RegionTransform part_prior = PartPrior(static_cast<FaceRegion>(r), face.transform);
    results[r] = search(r, part_prior, options_.part_search_radius * window * face.transform.scale);
  }

  // Face-lost detection.
  const bool good =
      face.valid && face_in_image && results[kFace].best_score >= options_.lost_threshold;
  low_score_run_ = good ? 0 : low_score_run_ + 1;
  bool found = true;
  if (reacquired && !good) {
    found = false;  // the locator's box did not match any view: keep looking
  } else if (low_score_run_ >= options_.lost_frames) {
    found = false;
  }
  tracking_ = found;
  if (!found) low_score_run_ = 0;

  for (int r = 0; r < num_regions(); ++r) {
    const NetworkResult& res = results[r];
    if (res.valid) {
      state.x[r] = res.x;
      state.regions[r].transform = res.transform;
      state.regions[r].best_view = res.best_view;
      state.regions[r].best_score = res.best_score;
      last_[r] = res.transform;
      have_last_[r] = true;
    } else {
      state.x[r] = Eigen::VectorXf::Zero(networks_[r]->num_views());
      have_last_[r] = false;
    }
  }
  state.face = state.regions[kFace].transform;
  state.confidence = std::clamp(
      results[kFace].valid && face_in_image ? results[kFace].best_score : 0.0f, 0.0f, 1.0f);
  state.face_found = found && face.valid;
  return state;
}

int Tracker::AddViewAt(FaceRegion r, const cv::Mat& grey, const RegionTransform& where) {
  const int i = static_cast<int>(r);
  if (!initialized_ || i >= num_regions() || !networks_[i]) return -1;
  CorrelationNetwork& net = *networks_[i];
  if (net.num_views() >= options_.max_views) return -1;
  ImagePyramid pyramid;
  pyramid.Build(grey, net.levels_needed());
  return net.AddView(pyramid, where);
}

bool Tracker::ReplaceNetwork(FaceRegion r, std::unique_ptr<CorrelationNetwork> network) {
  const int i = static_cast<int>(r);
  if (!initialized_ || i >= num_regions() || !networks_[i] || !network) return false;
  if (network->config().window != networks_[i]->config().window ||
      network->num_views() < networks_[i]->num_views()) {
    return false;
  }
  networks_[i] = std::move(network);
  return true;
}

}  // namespace mimic
