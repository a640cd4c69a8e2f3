// CorrelationNetwork: the replicated normalized-correlation network of one
// face region (paper §3). Each stored view has units replicated over a
// lattice of in-plane transformations — num_scales scales (scale_step^k)
// times num_rolls rolls (k * roll_step), each unit a precomputed warped
// copy of the view (ncc.h) — and over translation (every pixel position of
// the unit's pyramid level). The unit with the maximal response is
// selected, and the ensemble of all views' scores at that unit's
// transformation is the region's perceptual state X.
//
// Hybrid sampling/search (the paper's footnote 1): rather than evaluate
// every unit, Search() samples a window around the prior location and
// refines coarse to fine:
//   1. coarse level (fine + 1): every view at the prior's nearest scale and
//      roll, exhaustively over the search radius;
//   2. fine level: hill-climb over the 8 neighbouring positions with the
//      best view;
//   3. (search_pose) climb over neighbouring scale and roll units, each
//      followed by a translation climb, until no neighbour scores higher;
//   4. all views scored at the selected transformation (X); if another
//      view wins it becomes the selected unit and steps 2-3 repeat once;
//   5. sub-pixel position from a parabola through the scores around the
//      peak, and (search_pose) sub-unit roll from one through the
//      neighbouring roll units' scores at the peak (scale and X stay the
//      lattice unit's).
// Cost: steps 1 and 4 score every view at each position; views whose units
// share weights (ncc.h: SameWeights) are scored together (ScoreShared), so
// the patch statistics are summed once for all of them; the climbs reuse
// the scores of positions they have already visited. SearchUnbatched() is
// the same search scoring each unit alone with Score() and re-scoring every
// neighbour: the reference Search() is tested against (equal up to float
// rounding).
// SearchBruteForce() evaluates every unit of every view over the whole
// window with cv::matchTemplate (TM_CCOEFF_NORMED on each unit's bounding
// box, unweighted: its masked mode is twice as slow again here) — the
// reference the benchmark compares against. Its bounding-box images
// (BuildDenseUnits) are built by the caller, once: the tracker never needs
// them, and kept with every view they cost as much memory as its units.
//
// Memory: a view's units are 2 × 77 packed float templates (a and w, ~4 MB
// for a 64-pixel fine level); units of different views with equal weights
// share w (ncc.h: ShareWeights).
//
// Geometry: a RegionTransform (t, s, roll) maps canonical window point u
// (level-0 pixels, scale 1, centre c = ((W-1)/2, (H-1)/2)) to the image
// point p = t + s R(roll) (u - c), R(a) = [cos a, -sin a; sin a, cos a]
// (y down, so +roll is clockwise on screen).
//
// Thread-safety: Search/Scores are const and reentrant; AddView and
// statistics updates mutate and need exclusive access. Copies share their
// views' units (immutable) and pixels; statistics are only gathered while
// one network exists (calibration), before any copy is made.
#pragma once

#include <memory>

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "sender/track/ncc.h"
#include "sender/track/perceptual_state.h"
#include "sender/track/pyramid.h"
#include "sender/track/view.h"

namespace mimic {

struct NetworkConfig {
  cv::Size window;      // canonical window, level-0 pixels at scale 1
  int num_scales = 11;  // 1.07^-5 .. 1.07^5 = 0.71 .. 1.40
  float scale_step = 1.07f;
  int num_rolls = 7;
  float roll_step = 0.0698132f;  // 4 degrees
  // The fine (scoring) level is the first whose scale-1 window fits in
  // this many pixels on its longer side.
  int max_template_dim = 64;
  // Climb over scale/roll units (full face); false takes the prior's
  // nearest unit (parts, whose scale and roll come from the face).
  bool search_pose = true;
  // Elliptical window: > 0 weighs the view's pixels by an ellipse of
  // these semi-axes (fractions of the window's half width and half
  // height; soft 1-px edge) so the corners and the silhouette count less.
  float ellipse_x = 0.0f;
  float ellipse_y = 0.0f;
  float stats_s0 = 0.5f;  // View::Weights
  int stats_min_count = 5;
};

struct NetworkResult {
  bool valid = false;  // false: no view, or the window left the image
  RegionTransform transform;
  Eigen::VectorXf x;  // every view's score at the selected unit
  int best_view = -1;
  float best_score = -1.0f;
  int scale_index = 0;
  int roll_index = 0;
  int evaluations = 0;  // correlation units evaluated (for docs and tests)
  // The search reached a position of the image the pyramid does not hold
  // (ImagePyramid::Build with a region) and did not score it: the result
  // may differ from the whole frame's; search a whole pyramid again.
  bool clipped = false;
};

class CorrelationNetwork {
 public:
  explicit CorrelationNetwork(const NetworkConfig& config);

  const NetworkConfig& config() const { return config_; }
  int fine_level() const { return fine_level_; }
  int coarse_level() const { return fine_level_ + 1; }
  // Pyramid levels a frame needs for this network.
  int levels_needed() const { return fine_level_ + 2; }
  int num_views() const { return static_cast<int>(views_.size()); }
  const View& view(int i) const { return views_[i]; }
  float scale_at(int k) const { return scales_[k]; }
  float roll_at(int k) const { return rolls_[k]; }

  // The canonical window of `where` in the frame (level 0), CV_32FC1;
  // `pyramid` must hold it (Holds).
  cv::Mat Cut(const ImagePyramid& pyramid, const RegionTransform& where) const;
  // Whether `pyramid` holds every level-0 pixel Cut(pyramid, where) reads,
  // with `margin` pixels to spare (beyond the image's own edges nothing is
  // needed: the cut replicates them).
  bool Holds(const ImagePyramid& pyramid, const RegionTransform& where, float margin) const;
  // Cuts a new view at `where` and builds its units; returns its index.
  int AddView(const ImagePyramid& pyramid, const RegionTransform& where);
  // Adds a stored view (a profile's) whose size is the network's window;
  // `anchor` is its cut's centre relative to the window (anchor(i) of the
  // network it was saved from; zero for a view cut exactly on the window).
  int AddStoredView(View view, cv::Point2f anchor = {0.0f, 0.0f});
  // Where view i's cut's centre sits relative to the window asked for
  // (canonical level-0 pixels; under one fine-level pixel).
  cv::Point2f anchor(int i) const { return anchors_[i]; }
  // Adds the frame's window at `where` to view i's statistics; the units
  // use them after RebuildUnits().
  void Accumulate(int view, const ImagePyramid& pyramid, const RegionTransform& where);
  void RebuildUnits();

  // The hybrid search described above, around `prior` within `radius`
  // level-0 pixels. Every view takes part from step 1 on.
  NetworkResult Search(const ImagePyramid& pyramid, const RegionTransform& prior,
                       float radius) const;
  // Search() with every unit scored alone by Score(): the reference.
  NetworkResult SearchUnbatched(const ImagePyramid& pyramid, const RegionTransform& prior,
                                float radius) const;
  // Every view's score at the unit nearest to `at` (no search).
  NetworkResult ScoresAt(const ImagePyramid& pyramid, const RegionTransform& at) const;
  // Each view's fine units as bounding-box images ([view][unit]).
  struct DenseUnits {
    std::vector<std::vector<cv::Mat>> fine;
  };
  DenseUnits BuildDenseUnits() const;
  // Every unit of every view by cv::matchTemplate over the search window;
  // `dense` is this network's BuildDenseUnits() with its views as now.
  NetworkResult SearchBruteForce(const ImagePyramid& pyramid, const DenseUnits& dense,
                                 const RegionTransform& prior, float radius) const;

 private:
  class Level;  // a pyramid level at image positions (the .cc file)
  struct Units {
    std::vector<UnitTemplate> fine, coarse;  // [scale * num_rolls + roll]
  };
  int UnitIndex(int si, int ri) const { return si * config_.num_rolls + ri; }
  int NearestScale(float s) const;
  int NearestRoll(float r) const;
  // The view's canonical image at levels 0 .. coarse_level().
  std::vector<cv::Mat> CanonicalLevels(const View& view) const;
  // Unit (pass 0 fine, 1 coarse; scale si, roll ri): the view warped into
  // its bounding box, and (`weight` not null) the warped weights.
  void WarpUnit(const std::vector<cv::Mat>& canon, const cv::Mat& weights0, int pass, int si,
                int ri, cv::Mat* image, cv::Mat* weight) const;
  Units BuildUnits(const View& view) const;
  // Regroups every lattice point's units by shared weights (groups_).
  void GroupUnits();
  template <bool kBatched>
  NetworkResult SearchImpl(const ImagePyramid& pyramid, const RegionTransform& prior,
                           float radius) const;
  // Translation hill-climb at the fine level; updates x, y, score.
  template <bool kBatched>
  void Climb(const Level& level, int view, int unit, int* x, int* y, float* score,
             int* evaluations) const;
  template <bool kBatched>
  void Finish(const Level& level, int unit, int x, int y, NetworkResult* r) const;
  // s R(roll) p: a canonical offset as an image offset under t.
  cv::Point2f ToImage(const RegionTransform& t, cv::Point2f canonical) const;

  NetworkConfig config_;
  int fine_level_ = 0;
  std::vector<float> scales_, rolls_;
  std::vector<View> views_;
  // Per view; immutable once built and shared by copies of the network
  // (the online view learner's, sender/learn), so a copy costs no units.
  std::vector<std::shared_ptr<const Units>> units_;
  // Per view: where its cut's centre sits relative to the window asked for
  // (canonical level-0 pixels; under one fine-level pixel).
  std::vector<cv::Point2f> anchors_;
  // Views whose units at one lattice point have equal weights, scored
  // together; `units` point into units_ (kept alive by it, and by a copy's).
  struct Group {
    std::vector<int> views;
    std::vector<const UnitTemplate*> units;
  };
  // [level pass: 0 fine, 1 coarse][unit index] -> groups, views ascending.
  std::vector<std::vector<Group>> groups_[2];
};

}  // namespace mimic
