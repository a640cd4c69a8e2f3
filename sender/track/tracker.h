// Tracker: frames in, PerceptualState out (paper §3, sender's first half).
// Owns one CorrelationNetwork per region (full face, eyes, brows, mouth),
// the face locator used at start and after loss, and view clustering.
//
// Per frame:
//   - if the face is not being tracked: find it (manual ROI the first
//     time if given, else the Haar cascades); the first time, the found
//     window defines every region's canonical window (scale 1) and its
//     first view;
//   - the full-face network searches around the last face transform;
//     each part network searches a small window around where the face
//     transform puts it (region windows are anchored to the face);
//   - face-lost: a best full-face score below lost_threshold for
//     lost_frames frames in a row drops face_found and re-runs the locator
//     on each following frame until the face is back;
//   - face at the image's edge: when the face window, at the size the face
//     had when last found clear of the edges (its window grown by 30 %
//     inside the image; or the found size, if larger), reaches outside the
//     image where the face is found, the frame counts as a bad one towards
//     face-lost, cuts no view and reports confidence 0. Units that do not
//     fit the image score -1, so without this the scale climb shrinks the
//     window until it fits over what is left of a face leaving the
//     picture, and clustering cuts views of half a face and background
//     (franck.mp4 panned out of the frame: nine such full-face views in 15
//     frames); comparing with the previous frame's size only is not
//     enough, as the window then shrinks one step a frame;
//   - the frame's pyramid (pyramid.h) holds, while the face is tracked and
//     not learning, only the part of the frame every region's search can
//     reach around the face's last transform: each region's window at up to
//     two lattice scale steps above the face's last scale and any roll,
//     moved by the search radii plus a few fine-level pixels of climbing.
//     A search that reaches beyond it is repeated on the whole frame's
//     pyramid (whole_frame_searches()), so the scores and transforms are
//     the whole frame's; a frame then costs the face's size, not the
//     frame's. The locator's frames and learning use the whole frame;
//   - view clustering (when learning, paper §3; ViewClustering,
//     view_clustering.h): for each region, if no view scores >= theta, a
//     new view is cut from this frame at the place where the region's best
//     view was found in the previous frame, with the region's (initial)
//     window size; X then includes it.
//
// Region layout: windows are given in the face's canonical frame as
// fractions of the face window's width (defaults from the proportions of
// OpenCV's frontal-face box: eyes 11 % above the centre and 20 % to each
// side, brows 27 % above, mouth 34 % below); detected eyes replace the
// default eye (and brow) positions. The mouth window reaches down to the
// chin (16-52 % below the centre) so an open jaw — whose lower lip and chin
// drop and glide forward — stays inside it instead of leaving the window
// (its scores then saturate); the brow windows are tall enough (26 %) to
// keep a fully raised brow inside.
//
// Restoring (Restore, from a saved profile's plain values): the regions'
// windows and views are given, so nothing is cut on the first frame; the
// face is localised there (the manual ROI if given, else the cascades) and
// the face transform's scale is set to the found width over the stored
// face width, so the stored views are matched at the size they were cut.
//
// Thread-safety: not thread-safe; one owner calls Process().
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "common/base/status.h"
#include "sender/capture/frame.h"
#include "sender/track/correlation_network.h"
#include "sender/track/face_locator.h"
#include "sender/track/perceptual_state.h"
#include "sender/track/pyramid.h"
#include "sender/track/view_clustering.h"

namespace mimic {

// A region window in the face's canonical frame: centre offset from the
// face centre and size, both as fractions of the face window width.
struct RegionBox {
  float cx = 0.0f, cy = 0.0f, w = 0.3f, h = 0.2f;
};

struct RegionLayout {
  std::array<RegionBox, kNumFaceRegions> boxes = {{
      {0.0f, 0.0f, 1.0f, 1.0f},        // face (the whole window)
      {0.20f, -0.11f, 0.30f, 0.18f},   // left eye (subject's; image right)
      {-0.20f, -0.11f, 0.30f, 0.18f},  // right eye
      {0.20f, -0.27f, 0.32f, 0.26f},   // left brow
      {-0.20f, -0.27f, 0.32f, 0.26f},  // right brow
      {0.0f, 0.34f, 0.46f, 0.36f},     // mouth, down to the chin
  }};
};

struct TrackerOptions {
  std::string cascade_dir = "/usr/share/opencv4/haarcascades";
  std::optional<cv::Rect> roi;  // manual initial face window (pixels)
  RegionLayout layout;
  bool parts = true;                 // false: full face only
  NetworkConfig lattice;             // scales, rolls, template size (window is set per region)
  bool learn = false;                // view clustering on every frame
  float theta = 0.7f;                // clustering threshold (paper §3)
  int max_views = 12;                // per region; clustering stops adding beyond
  float lost_threshold = 0.45f;      // best face score below this ...
  int lost_frames = 5;               // ... for this many frames = lost
  float face_search_radius = 0.15f;  // fraction of the face window width
  float part_search_radius = 0.06f;
  bool accumulate_statistics = false;  // gather per-view statistics while learning
  // The full-face views' elliptical weighting (NetworkConfig::ellipse_*):
  // the silhouette, hair and background in the window's corners lie at
  // other depths than the features (under perspective they slide against
  // them as the head moves) and do not move with the face at all; 0 = off.
  float face_ellipse_x = 0.8f;
  float face_ellipse_y = 0.9f;
};

// Whether a window of `window` pixels (level 0, scale 1) placed by `t` lies
// wholly inside an image of `image` pixels: its four corners do (pixel
// centres, so the last column is image.width - 1).
bool WindowInImage(const RegionTransform& t, cv::Size window, cv::Size image);

// Parses a manual face window "X,Y,W,H" (pixels, W and H > 0) for
// TrackerOptions::roi; kInvalidArgument naming --roi otherwise.
StatusOr<cv::Rect> ParseRoi(const std::string& text);

// A tracker's learned state as plain values (what a profile stores).
struct StoredRegion {
  bool present = false;
  RegionBox box;  // canonical window, fractions of the face width
  // Canonical templates, CV_32FC1, all box.w × box.h face widths in size
  // (grey − 128, as the pyramid stores them); variances empty or the same
  // size as their view.
  std::vector<cv::Mat> views;
  std::vector<cv::Mat> variances;
  // Per view: CorrelationNetwork::anchor (canonical level-0 px); empty:
  // every view cut exactly on its window.
  std::vector<cv::Point2f> anchors;
};

struct StoredTracker {
  float face_width_px = 0;  // the face window's width at head scale 1
  std::array<StoredRegion, kNumFaceRegions> regions;
};

class Tracker {
 public:
  static StatusOr<std::unique_ptr<Tracker>> Create(const TrackerOptions& options);
  // A tracker with `stored`'s windows and views (learning off; `options`'
  // layout and parts are replaced by the stored regions: the face only, or
  // every region). kInvalidArgument naming the region and view when the
  // stored state is inconsistent: no face region, a view whose size is not
  // its region's window, views of one region differing in size, a
  // variance of the wrong size or negative, non-finite values, or a face
  // width under 16 pixels.
  static StatusOr<std::unique_ptr<Tracker>> Restore(const TrackerOptions& options,
                                                    const StoredTracker& stored);

  // kInvalidArgument for an empty or non-8-bit-grey frame; otherwise a
  // state (face_found false until the face has been found).
  StatusOr<PerceptualState> Process(const Frame& frame);

  void set_learning(bool on) { options_.learn = on; }
  // Forgets where the face was: the next frame runs the locator, as after
  // a loss (for a video reopened at its start after calibrating on it,
  // where the face is no longer where the last frame left it).
  void Relocalize();
  // Cuts a view of region `r` from `grey` (CV_8UC1) at `where`, the
  // region's transform in that frame, as clustering would (calibration
  // chooses such frames itself). Returns the view's index, or -1 when the
  // region has no network yet or already holds max_views.
  int AddViewAt(FaceRegion r, const cv::Mat& grey, const RegionTransform& where);
  // Replaces region r's network by `network` (views learned elsewhere,
  // sender/learn): same window, at least as many views; the next frame is
  // scored with it. Ignored (false) otherwise.
  bool ReplaceNetwork(FaceRegion r, std::unique_ptr<CorrelationNetwork> network);
  // Rebuilds every unit with the per-view statistics gathered so far.
  void ApplyStatistics();

  bool initialized() const { return initialized_; }
  // Region r's network; only once initialized() (the first face found or a
  // profile restored) and for r < num_regions().
  const CorrelationNetwork& network(FaceRegion r) const {
    MIMIC_CHECK(networks_[static_cast<int>(r)] != nullptr);
    return *networks_[static_cast<int>(r)];
  }
  int num_regions() const { return options_.parts ? kNumFaceRegions : 1; }
  const TrackerOptions& options() const { return options_; }
  // Face window at scale 1 (level-0 pixels), once initialized.
  cv::Size face_window() const { return face_window_; }
  int64_t relocalisations() const { return relocalisations_; }
  // Searches repeated on the whole frame because they reached beyond the
  // part of it the pyramid held.
  int64_t whole_frame_searches() const { return whole_frame_searches_; }

  // Where region r's window sits for a given face transform.
  RegionTransform PartPrior(FaceRegion r, const RegionTransform& face) const;
  // The part of the frame (level-0 pixels, not clipped to the image) the
  // regions' searches around `face` reach, as the header describes.
  cv::Rect SearchRegion(const RegionTransform& face) const;

 private:
  explicit Tracker(const TrackerOptions& options, FaceLocator locator);
  void Initialize(const RegionTransform& face, int window,
                  const std::optional<FaceDetection>& detection);
  std::optional<RegionTransform> Localize(const cv::Mat& grey, bool first);

  TrackerOptions options_;
  FaceLocator locator_;
  ImagePyramid pyramid_;
  std::array<std::unique_ptr<CorrelationNetwork>, kNumFaceRegions> networks_;
  std::array<RegionBox, kNumFaceRegions> boxes_;  // as placed at initialization
  bool initialized_ = false;
  bool localized_once_ = false;  // the manual ROI applies to the first localisation only
  bool tracking_ = false;  // a face transform to search around exists
  int low_score_run_ = 0;
  // The face's scale when last found clear of the image's edges: near an
  // edge the found scale may only shrink because a larger window no longer
  // fits, and the locator's box around a face coming back into the picture
  // may be only what is in view (kept across losses for that reason).
  float inside_scale_ = 1.0f;
  cv::Size face_window_;
  std::array<RegionTransform, kNumFaceRegions> last_;  // previous frame's winners
  std::array<bool, kNumFaceRegions> have_last_{};
  int64_t relocalisations_ = 0;
  int64_t whole_frame_searches_ = 0;
};

}  // namespace mimic
