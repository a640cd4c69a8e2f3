// ViewClustering: how a region's views are learned while tracking (paper
// §3, "view clustering"). After a region's network has searched a frame:
//
//   - if no view scores at least theta, the frame shows the region in a
//     way no stored view covers: a new view is cut from this frame where
//     the region was found in the previous frame (with the region's
//     window), and the search runs again, so the maximal unit — now likely
//     the new view — is selected and X includes it;
//   - views are cut only while something face-like is matched at all (the
//     caller says so: `may_cut`) and while the region has fewer than
//     max_views;
//   - with statistics on, a frame whose best view scores at least theta
//     adds to that view's per-pixel statistics
//     (CorrelationNetwork::Accumulate).
//
// Units: scores are normalized correlations in [-1, 1]; transforms and
// radii in level-0 pixels.
// Thread-safety: a value; Update is const, the network it is given is not.
#pragma once

#include "sender/track/correlation_network.h"
#include "sender/track/pyramid.h"

namespace mimic {

struct ViewClusteringOptions {
  float theta = 0.7f;  // the paper's clustering threshold
  int max_views = 12;  // per region
  bool accumulate_statistics = false;
};

class ViewClustering {
 public:
  explicit ViewClustering(ViewClusteringOptions options) : options_(options) {}

  // `found`: `net`'s search of `pyramid` around `at` within `radius`.
  // `previous`: where the region was found in the previous frame (null:
  // it was not). Returns `found`, or the search repeated after a new view
  // was cut.
  NetworkResult Update(CorrelationNetwork& net, const ImagePyramid& pyramid,
                       const RegionTransform& at, float radius, NetworkResult found,
                       const RegionTransform* previous, bool may_cut) const;

  const ViewClusteringOptions& options() const { return options_; }

 private:
  ViewClusteringOptions options_;
};

}  // namespace mimic
