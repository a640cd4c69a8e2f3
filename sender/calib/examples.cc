#include "sender/calib/examples.h"

#include <algorithm>
#include <cmath>

namespace mimic {

StatusOr<std::vector<ExampleSet>> PairByTarget(const std::vector<CalibrationTarget>& targets,
                                               const std::vector<LabelledScores>& frames,
                                               Coupling coupling) {
  if (targets.empty()) return InvalidArgument("calibration: no target expressions");
  const int nt = static_cast<int>(targets.size());
  for (const auto& f : frames) {
    if (f.target < -1 || f.target >= nt) {
      return InvalidArgument("calibration: frame labelled with target " +
                             std::to_string(f.target) + " of " + std::to_string(nt));
    }
  }
  std::vector<ExampleSet> sets;
  for (int r = 0; r < kNumFaceRegions; ++r) {
    const auto region = static_cast<FaceRegion>(r);
    std::vector<int> outputs = RegionOutputs(region, coupling);
    if (outputs.empty()) continue;
    int dim = 0;
    for (const auto& f : frames) dim = std::max(dim, static_cast<int>(f.x[r].size()));
    if (dim == 0) continue;
    std::vector<Eigen::VectorXd> sum(nt, Eigen::VectorXd::Zero(dim));
    std::vector<int> count(nt, 0);
    for (const auto& f : frames) {
      if (f.target < 0 || f.x[r].size() != dim || !f.x[r].allFinite()) continue;
      sum[f.target] += f.x[r].cast<double>();
      ++count[f.target];
    }
    ExampleSet set;
    set.region = region;
    set.outputs = outputs;
    int n = 0;
    for (int k = 0; k < nt; ++k) n += count[k] > 0;
    if (n == 0) continue;
    set.x.resize(n, dim);
    set.y.resize(n, static_cast<int>(outputs.size()));
    int i = 0;
    double sq = 0;
    int used = 0;
    for (const auto& f : frames) {
      if (f.target < 0 || f.x[r].size() != dim || !f.x[r].allFinite()) continue;
      sq += (f.x[r].cast<double>() - sum[f.target] / count[f.target]).squaredNorm();
      ++used;
    }
    set.noise_rms = used > 0 ? std::sqrt(sq / used) : 0.0;
    for (int k = 0; k < nt; ++k) {
      if (count[k] == 0) continue;
      set.x.row(i) = (sum[k] / count[k]).cast<float>().transpose();
      for (size_t o = 0; o < outputs.size(); ++o) set.y(i, static_cast<int>(o)) = targets[k].y[outputs[o]];
      set.labels.push_back(targets[k].name);
      ++i;
    }
    sets.push_back(std::move(set));
  }
  if (sets.empty()) return InvalidArgument("calibration: no region has labelled frames with scores");
  return sets;
}

StatusOr<Mapper> FitMapper(const std::vector<ExampleSet>& sets, Coupling coupling,
                           const RbfOptions& options, bool noise_ridge) {
  std::vector<RegionInterpolator> regions;
  for (const auto& s : sets) {
    RbfOptions o = options;
    if (noise_ridge) o.ridge += static_cast<float>(s.noise_rms);
    auto rbf = Rbf::Fit(s.x, s.y, o);
    if (!rbf.ok()) return rbf.status().WithContext(std::string("region ") + FaceRegionName(s.region));
    RegionInterpolator ri;
    ri.region = s.region;
    ri.outputs = s.outputs;
    ri.rbf = std::move(rbf).value();
    regions.push_back(std::move(ri));
  }
  return Mapper::Create(coupling, std::move(regions));
}

double ScoreNoise(const std::vector<LabelledScores>& frames, int region, int dim) {
  std::vector<double> d;
  for (size_t i = 1; i < frames.size(); ++i) {
    const auto& a = frames[i - 1].x[region];
    const auto& b = frames[i].x[region];
    if (a.size() != dim || b.size() != dim) continue;
    d.push_back((a - b).norm());
  }
  if (d.empty()) return 0.0;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2] / std::sqrt(2.0);
}

}  // namespace mimic
