// Calibrator::FinishTaught: calibration labelled by the landmark teacher
// (calibrator.h, landmark_teacher.h).
#include <algorithm>
#include <cmath>

#include "common/face/face_model.h"
#include "sender/calib/calibrator.h"
#include "sender/calib/linear_readout.h"
#include "sender/profile/profile_io.h"

namespace mimic {
namespace {

// A frame earns a view only if this many trusted frames carry a label
// within kSupportRadius of its own: one misfitted frame is not an
// expression.
constexpr int kMinSupport = 3;
constexpr float kSupportRadius = 0.2f;

}  // namespace

StatusOr<CalibrationResult> Calibrator::FinishTaught(const ProgressFn& progress) {
  // The face model and its fields (~8 MB) are gone before the fit: only
  // the landmarks' basis is read from them.
  LandmarkBasis basis = MakeLandmarkBasis(MuscleFieldsFromModel(FaceModel()));
  return FinishTaught(std::move(basis), progress);
}

StatusOr<CalibrationResult> Calibrator::FinishTaught(const MuscleFields& fields,
                                                     const ProgressFn& progress) {
  return FinishTaught(MakeLandmarkBasis(fields), progress);
}

StatusOr<CalibrationResult> Calibrator::FinishTaught(LandmarkBasis basis,
                                                     const ProgressFn& progress) {
  CalibrationResult result;
  LandmarkTeacher teacher(std::move(basis), options_.teacher);
  std::vector<std::optional<Landmarks>> landmarks;
  landmarks.reserve(kept_.size());
  for (const CalibrationFrame& f : kept_) landmarks.push_back(f.landmarks);
  result.taught = teacher.FitIdentity(landmarks);
  std::vector<int> trusted;
  for (size_t i = 0; i < result.taught.size(); ++i) {
    if (result.taught[i].trusted) trusted.push_back(static_cast<int>(i));
  }
  if (static_cast<int>(trusted.size()) < options_.taught_min_frames) {
    return Unavailable("calibration: the landmark observer fitted the face in " +
                       std::to_string(trusted.size()) + " of " + std::to_string(seen_) +
                       " frames (" + std::to_string(lost_) + " without a tracked face); need " +
                       std::to_string(options_.taught_min_frames) +
                       ": face the camera, unobstructed, in good light");
  }

  // More views where the labels say the region did something its views do
  // not cover (the paper's clustering rule, with the teacher's distance).
  const int regions = tracker_->num_regions();
  for (int r = 0; r < regions; ++r) {
    const auto region = static_cast<FaceRegion>(r);
    const std::vector<int> outputs = TaughtOutputs(region, options_.coupling);
    if (outputs.empty() || tracker_->network(region).num_views() == 0) continue;
    std::vector<Eigen::VectorXf> label(kept_.size());
    for (int i : trusted) label[i] = RestrictToOutputs(result.taught[i].y, outputs);
    std::vector<Eigen::VectorXf> covered;
    const int n = tracker_->network(region).num_views();
    int f = 0;
    for (int v = 0; v < n; ++v) {
      while (f < static_cast<int>(kept_.size()) && kept_[f].view_count[r] <= v) ++f;
      if (f == static_cast<int>(kept_.size())) break;
      if (result.taught[f].trusted) covered.push_back(label[f]);
    }
    if (covered.empty()) covered.push_back(Eigen::VectorXf::Zero(static_cast<int>(outputs.size())));
    std::vector<int> supported;
    for (int i : trusted) {
      int near = 0;
      for (int j : trusted) near += (label[j] - label[i]).norm() <= kSupportRadius;
      if (near > kMinSupport) supported.push_back(i);
    }
    while (tracker_->network(region).num_views() < options_.taught_max_views) {
      int best = -1;
      float farthest = region == FaceRegion::kFace ? options_.taught_pose_view_distance
                                                   : options_.taught_view_distance;
      for (int i : supported) {
        float d = std::numeric_limits<float>::max();
        for (const auto& c : covered) d = std::min(d, (label[i] - c).norm());
        if (d > farthest) {
          farthest = d;
          best = i;
        }
      }
      if (best < 0) break;
      if (tracker_->AddViewAt(region, kept_[best].frame.grey, kept_[best].At(r)) < 0) {
        break;
      }
      covered.push_back(label[best]);
    }
    result.view_labels[r] = std::move(covered);
  }

  const int64_t total = static_cast<int64_t>(kept_.size());
  result.rescored = Rescore([&](int64_t done, int64_t) {
    if (progress) progress(done, total);
  });
  for (int r = 0; r < regions; ++r) {
    const auto region = static_cast<FaceRegion>(r);
    const std::vector<int> outputs = TaughtOutputs(region, options_.coupling);
    const int dim = tracker_->network(region).num_views();
    if (outputs.empty() || dim == 0) continue;
    std::vector<int> rows;
    for (int i : trusted) {
      const Eigen::VectorXf& x = result.rescored[i].x[r];
      if (x.size() == dim && x.allFinite()) rows.push_back(i);
    }
    if (rows.empty()) continue;
    ExampleSet set;
    set.region = region;
    set.outputs = outputs;
    set.x.resize(static_cast<int>(rows.size()), dim);
    set.y.resize(static_cast<int>(rows.size()), static_cast<int>(outputs.size()));
    for (size_t k = 0; k < rows.size(); ++k) {
      set.x.row(static_cast<int>(k)) = result.rescored[rows[k]].x[r].transpose();
      set.y.row(static_cast<int>(k)) = RestrictToOutputs(result.taught[rows[k]].y, outputs).transpose();
    }
    set.noise_rms = ScoreNoise(result.rescored, r, dim);
    result.examples.push_back(std::move(set));
  }
  if (result.examples.empty()) {
    return Unavailable("calibration: no region has views with trusted landmark labels");
  }
  std::vector<RegionInterpolator> interpolators;
  for (const ExampleSet& set : result.examples) {
    MIMIC_ASSIGN_OR_RETURN(Rbf readout, FitLinearReadout(set.x, set.y, options_.taught_ridge,
                                                            options_.taught_max_gain));
    interpolators.push_back({set.region, set.outputs, std::move(readout)});
  }
  MIMIC_ASSIGN_OR_RETURN(result.mapper,
                         Mapper::Create(options_.coupling, std::move(interpolators)));
  result.profile = MakeProfile(result.mapper, {});
  result.profile.set_calibration_mode(profile::CALIBRATION_MODE_TAUGHT);
  for (int r = 0; r < regions; ++r) {
    result.views[r] = tracker_->network(static_cast<FaceRegion>(r)).num_views();
  }
  MIMIC_RETURN_IF_ERROR(ValidateProfile(result.profile).WithContext("calibration produced"));
  result.teacher = std::move(teacher);
  return result;
}

}  // namespace mimic
