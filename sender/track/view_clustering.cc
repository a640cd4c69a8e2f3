#include "sender/track/view_clustering.h"

#include <utility>

namespace mimic {

NetworkResult ViewClustering::Update(CorrelationNetwork& net, const ImagePyramid& pyramid,
                                     const RegionTransform& at, float radius,
                                     NetworkResult found, const RegionTransform* previous,
                                     bool may_cut) const {
  NetworkResult res = std::move(found);
  if (may_cut && res.valid && previous != nullptr && res.best_score < options_.theta &&
      net.num_views() < options_.max_views) {
    net.AddView(pyramid, *previous);
    res = net.Search(pyramid, at, radius);
  }
  if (options_.accumulate_statistics && res.valid && res.best_score >= options_.theta) {
    net.Accumulate(res.best_view, pyramid, res.transform);
  }
  return res;
}

}  // namespace mimic
