// The only translation unit that includes dlib: its detector and shape
// predictor are header templates that take long to compile.
#include "sender/observe/landmark_detector.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <iterator>
#include <map>
#include <mutex>
#include <utility>
#include <vector>

#include <dlib/image_processing.h>
#include <dlib/image_processing/frontal_face_detector.h>
#include <dlib/opencv/cv_image.h>
#include <opencv2/imgproc.hpp>

namespace mimic {
namespace {

// dlib's frontal detector scans an 80×80 window; the boxes it reports are
// tighter than the window, and at native scale it finds boxes down to about
// 50 px (the test portrait shrunk: a 50 px box found, 45 px not). A search
// for smaller faces runs on an upsampled frame.
constexpr float kReliableFacePx = 60.0f;
// Upsampling a large frame costs more than it finds: the full search never
// scans more than this many pixels.
constexpr double kMaxSearchPixels = 1280.0 * 960.0;
// The side of the HOG detector's cells, pixels of the image it scans.
constexpr double kHogCellPx = 8.0;
// A whole-frame search of a wider frame scans a copy reduced to this width
// first: the scan costs the pixels scanned, and a face in such a frame is
// usually large. Only when the copy shows no face is the frame scanned at
// the scale min_face_px needs.
constexpr int kQuickSearchWidth = 640;

struct Box {
  float x, y, w, h;
};

// Whether `b` is within `fraction` of `anchor`'s side of it, in centre and side.
bool Within(const Box& b, const Box& anchor, float fraction) {
  const float dx = (b.x + b.w / 2) - (anchor.x + anchor.w / 2);
  const float dy = (b.y + b.h / 2) - (anchor.y + anchor.h / 2);
  return std::hypot(dx, dy) <= fraction * anchor.w && std::abs(b.w - anchor.w) <= fraction * anchor.w;
}

// The shape predictor is ~100 MB; the detectors of one process (the
// calibration's and online learner's, the observed face's) share one copy
// per model file. dlib documents a shape_predictor as usable from several
// threads at once without synchronisation.
using SharedPredictor = std::shared_ptr<const dlib::shape_predictor>;

StatusOr<SharedPredictor> LoadPredictor(const std::string& path) {
  static std::mutex mu;
  static std::map<std::string, std::weak_ptr<const dlib::shape_predictor>> loaded;
  std::lock_guard<std::mutex> lock(mu);
  if (SharedPredictor p = loaded[path].lock()) return p;
  auto predictor = std::make_shared<dlib::shape_predictor>();
  try {
    dlib::deserialize(path) >> *predictor;
  } catch (const std::exception& e) {
    return Corrupt(path + ": not a dlib shape predictor: " + e.what());
  }
  if (predictor->num_parts() != static_cast<unsigned long>(kNumLandmarks)) {
    return Corrupt(path + ": shape predictor has " + std::to_string(predictor->num_parts()) +
                   " points, want " + std::to_string(kNumLandmarks));
  }
  loaded[path] = predictor;
  return SharedPredictor(std::move(predictor));
}

// The points that move with the head, not with the face's expression: the
// nose and the eyes' corners (lids, brows, lips and jaw all move).
constexpr int kRigidPoints[] = {27, 28, 29, 30, 31, 33, 35, 36, 39, 42, 45};

struct RigidPose {
  Eigen::Vector2f centre;
  float spread;  // RMS distance of the rigid points from their centre
};

RigidPose RigidFrame(const Landmarks& l) {
  Eigen::Vector2f c = Eigen::Vector2f::Zero();
  for (const int i : kRigidPoints) c += l.p[i];
  c /= static_cast<float>(std::size(kRigidPoints));
  float ss = 0;
  for (const int i : kRigidPoints) ss += (l.p[i] - c).squaredNorm();
  return {c, std::sqrt(ss / static_cast<float>(std::size(kRigidPoints)))};
}

}  // namespace

struct LandmarkDetector::Impl {
  // Following: the box the predictor runs in between scans, and where the
  // last scan's box sat in its points' frame (offset and side over spread).
  struct Held {
    Box box;
    Eigen::Vector2f offset;  // box centre − points' centre, over spread
    float side = 0;          // box side over spread
    float spread = 0;        // the points' spread at the scan
    float score = 0;         // the scan's detector score
    int since_scan = 0;
  };
  std::optional<Held> follow;
  dlib::frontal_face_detector detector = dlib::get_frontal_face_detector();
  SharedPredictor predictor;
  std::optional<Box> anchor;  // the box the tracking crop is centred on
  cv::Mat scratch;

  // Best detection in `grey` rescaled by `scale`, as a box in the pixels of
  // `grey`'s parent frame offset by `origin`.
  std::optional<std::pair<Box, float>> Scan(const cv::Mat& grey, double scale, cv::Point origin,
                                            float threshold) {
    const cv::Mat* image = &grey;
    if (std::abs(scale - 1.0) > 1e-3) {
      cv::resize(grey, scratch, cv::Size(), scale, scale,
                 scale < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR);
      image = &scratch;
    }
    if (image->cols < 40 || image->rows < 40) return std::nullopt;
    std::vector<dlib::rect_detection> found;
    detector(dlib::cv_image<unsigned char>(*image), found, threshold);
    if (found.empty()) return std::nullopt;
    const auto best =
        std::max_element(found.begin(), found.end(), [](const auto& a, const auto& b) {
          return a.detection_confidence < b.detection_confidence;
        });
    const dlib::rectangle& r = best->rect;
    const float inv = static_cast<float>(1.0 / scale);
    Box box{origin.x + r.left() * inv, origin.y + r.top() * inv, r.width() * inv, r.height() * inv};
    return std::make_pair(box, static_cast<float>(best->detection_confidence));
  }

  Landmarks Fit(const cv::Mat& grey, const Box& b, float score) const {
    const dlib::rectangle rect(std::lround(b.x), std::lround(b.y), std::lround(b.x + b.w - 1),
                               std::lround(b.y + b.h - 1));
    const dlib::full_object_detection shape =
        (*predictor)(dlib::cv_image<unsigned char>(grey), rect);
    Landmarks out;
    for (int i = 0; i < kNumLandmarks; ++i) {
      out.p[i] = Eigen::Vector2f(static_cast<float>(shape.part(i).x()),
                                 static_cast<float>(shape.part(i).y()));
    }
    out.box_x = b.x;
    out.box_y = b.y;
    out.box_w = b.w;
    out.box_h = b.h;
    out.detector_score = score;
    return out;
  }

  // The points in the held box, the box moved with them when they left it;
  // nullopt when their size says the face is not what the scan found.
  std::optional<Landmarks> FollowInto(const cv::Mat& grey) {
    Held& f = *follow;
    Landmarks l = Fit(grey, f.box, f.score);
    const RigidPose now = RigidFrame(l);
    const float ratio = now.spread / f.spread;
    if (!(ratio < kFollowSpread && ratio > 1.0f / kFollowSpread)) return std::nullopt;
    const Eigen::Vector2f centre = now.centre + f.offset * now.spread;
    const float side = f.side * now.spread;
    const Box implied{centre.x() - side / 2, centre.y() - side / 2, side, side};
    if (!Within(implied, f.box, kFollowHold)) {
      f.box = implied;
      l = Fit(grey, f.box, f.score);
    }
    ++f.since_scan;
    return l;
  }

  // After a scan found `b`. While `b` is within `hold` of the held box the
  // scan only confirms the face (the held box stays, so a still face keeps
  // its box across scans that step by a sixth in size); otherwise the
  // points are fitted in `b` and the box sits where `b` does in their
  // frame from then on.
  Landmarks Scanned(const cv::Mat& grey, const Box& b, float score, float hold) {
    if (follow && Within(b, follow->box, hold)) {
      Landmarks l = Fit(grey, follow->box, score);
      follow->spread = RigidFrame(l).spread;
      follow->score = score;
      follow->since_scan = 0;
      return l;
    }
    Landmarks l = Fit(grey, b, score);
    const RigidPose at = RigidFrame(l);
    if (!(at.spread > 1.0f)) {
      follow.reset();
      return l;
    }
    const Eigen::Vector2f box_centre(b.x + b.w / 2, b.y + b.h / 2);
    follow = Held{b, (box_centre - at.centre) / at.spread, b.w / at.spread, at.spread, score, 0};
    return l;
  }
};

StatusOr<std::unique_ptr<LandmarkDetector>> LandmarkDetector::Create(
    const LandmarkDetectorOptions& options) {
  if (options.min_face_px < 20 || options.min_face_px > 4096) {
    return InvalidArgument("landmark detector: min_face_px must be in [20, 4096]");
  }
  if (options.track_face_px < 80 || options.track_face_px > 1024) {
    return InvalidArgument("landmark detector: track_face_px must be in [80, 1024]");
  }
  if (!(options.crop_factor >= 1.2f && options.crop_factor <= 8.0f)) {
    return InvalidArgument("landmark detector: crop_factor must be in [1.2, 8]");
  }
  if (!(options.crop_hold >= 0.0f && options.crop_hold <= 0.3f)) {
    return InvalidArgument("landmark detector: crop_hold must be in [0, 0.3]");
  }
  if (options.redetect_every < 1 || options.redetect_every > 100) {
    return InvalidArgument("landmark detector: redetect_every must be in [1, 100]");
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(options.model_path, ec)) {
    return NotFound(options.model_path +
                    ": landmark model not found (Debian package libdlib-data)");
  }
  auto impl = std::make_unique<Impl>();
  MIMIC_ASSIGN_OR_RETURN(impl->predictor, LoadPredictor(options.model_path));
  return std::unique_ptr<LandmarkDetector>(new LandmarkDetector(options, std::move(impl)));
}

LandmarkDetector::LandmarkDetector(LandmarkDetectorOptions options, std::unique_ptr<Impl> impl)
    : options_(std::move(options)), impl_(std::move(impl)) {}

LandmarkDetector::~LandmarkDetector() = default;

void LandmarkDetector::Reset() {
  impl_->anchor.reset();
  impl_->follow.reset();
}

std::optional<Landmarks> LandmarkDetector::Detect(const cv::Mat& grey) {
  if (grey.empty() || grey.type() != CV_8UC1) return std::nullopt;
  try {
    const bool following = options_.track && options_.redetect_every > 1;
    if (following && impl_->follow && impl_->follow->since_scan < options_.redetect_every - 1) {
      if (std::optional<Landmarks> l = impl_->FollowInto(grey)) return l;
    }
    ++scans_;
    std::optional<std::pair<Box, float>> hit;
    if (options_.track && impl_->anchor) {
      const Box& p = *impl_->anchor;
      const float side = std::max(p.w, p.h);
      const float crop_side = options_.crop_factor * side;
      // The origin on the HOG cells of the scan's scale: while the anchor
      // holds, a face moving inside the crop crosses the same cells a
      // search of the whole frame at that scale would.
      const double scale = options_.track_face_px / side;
      const double cell = kHogCellPx / scale;
      const int x0 = static_cast<int>(std::floor((p.x + p.w / 2 - crop_side / 2) / cell) * cell);
      const int y0 = static_cast<int>(std::floor((p.y + p.h / 2 - crop_side / 2) / cell) * cell);
      const cv::Rect crop = cv::Rect(x0, y0, static_cast<int>(std::ceil(crop_side + cell)),
                                     static_cast<int>(std::ceil(crop_side + cell))) &
                            cv::Rect(0, 0, grey.cols, grey.rows);
      if (crop.area() > 0) {
        hit = impl_->Scan(grey(crop), scale, crop.tl(),
                          options_.detect_threshold);
      }
    }
    if (!hit) {
      ++full_searches_;
      if (grey.cols > kQuickSearchWidth) {
        hit = impl_->Scan(grey, static_cast<double>(kQuickSearchWidth) / grey.cols, cv::Point(0, 0),
                          options_.detect_threshold);
      }
    }
    if (!hit) {
      double scale = std::max(1.0, static_cast<double>(kReliableFacePx) / options_.min_face_px);
      const double pixels = static_cast<double>(grey.cols) * grey.rows;
      scale = std::max(1.0, std::min(scale, std::sqrt(kMaxSearchPixels / pixels)));
      hit = impl_->Scan(grey, scale, cv::Point(0, 0), options_.detect_threshold);
    }
    if (!hit) {
      impl_->anchor.reset();
      impl_->follow.reset();
      return std::nullopt;
    }
    const Box& b = hit->first;
    if (!impl_->anchor || !Within(b, *impl_->anchor, options_.crop_hold)) impl_->anchor = b;
    if (!following) return impl_->Fit(grey, b, hit->second);
    return impl_->Scanned(grey, b, hit->second, options_.crop_hold);
  } catch (const std::exception&) {
    // dlib reports impossible image geometry by throwing; a frame it cannot
    // read is a frame without a face, never a crash of the caller.
    impl_->anchor.reset();
    impl_->follow.reset();
    return std::nullopt;
  }
}

}  // namespace mimic
