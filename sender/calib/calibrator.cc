#include "sender/calib/calibrator.h"

#include <chrono>

#include "sender/profile/profile_io.h"
#include "sender/track/pyramid.h"

namespace mimic {

Calibrator::Calibrator(const CalibratorOptions& options, std::unique_ptr<Tracker> tracker)
    : options_(options), tracker_(std::move(tracker)) {}

StatusOr<std::unique_ptr<Calibrator>> Calibrator::Create(const CalibratorOptions& options) {
  TrackerOptions t = options.tracker;
  t.learn = true;
  MIMIC_ASSIGN_OR_RETURN(std::unique_ptr<Tracker> tracker, Tracker::Create(t));
  return std::unique_ptr<Calibrator>(new Calibrator(options, std::move(tracker)));
}

std::unique_ptr<Tracker> Calibrator::ReleaseTracker() {
  tracker_->set_learning(false);
  return std::move(tracker_);
}

Status Calibrator::AddFrame(const Frame& frame, int label, bool keep) {
  MIMIC_CHECK(tracker_ != nullptr);
  ++seen_;
  MIMIC_ASSIGN_OR_RETURN(PerceptualState state, tracker_->Process(frame));
  if (!state.face_found) {
    ++lost_;
    return Status::Ok();
  }
  if (!keep) return Status::Ok();
  CalibrationFrame f;
  f.frame = frame;
  f.frame.grey = frame.grey.clone();  // the source may reuse its buffer
  f.state = std::move(state);
  f.label = label;
  kept_.push_back(std::move(f));
  return Status::Ok();
}

std::vector<LabelledScores> Calibrator::Rescore(const ProgressFn& progress) {
  std::vector<LabelledScores> out;
  out.reserve(kept_.size());
  const int regions = tracker_->num_regions();
  int levels = 1;
  for (int r = 0; r < regions; ++r) {
    levels = std::max(levels, tracker_->network(static_cast<FaceRegion>(r)).levels_needed());
  }
  ImagePyramid pyramid;
  for (size_t i = 0; i < kept_.size(); ++i) {
    const CalibrationFrame& f = kept_[i];
    pyramid.Build(f.frame.grey, levels);
    LabelledScores s;
    s.target = f.label;
    for (int r = 0; r < regions; ++r) {
      const CorrelationNetwork& net = tracker_->network(static_cast<FaceRegion>(r));
      if (net.num_views() == 0) continue;
      const NetworkResult res = net.ScoresAt(pyramid, f.state.regions[r].transform);
      if (res.valid) s.x[r] = res.x;
    }
    out.push_back(std::move(s));
    if (progress) progress(static_cast<int64_t>(i + 1), static_cast<int64_t>(kept_.size()));
  }
  return out;
}

StatusOr<CalibrationResult> Calibrator::FinishModelDriven(
    const std::vector<CalibrationTarget>& targets, const ProgressFn& progress) {
  if (kept_.empty()) {
    return InvalidArgument("calibration: no labelled frame with a tracked face (" +
                           std::to_string(seen_) + " frames seen, " + std::to_string(lost_) +
                           " without a face)");
  }
  CalibrationResult result;
  result.rescored = Rescore(progress);
  MIMIC_ASSIGN_OR_RETURN(result.examples,
                         PairByTarget(targets, result.rescored, options_.coupling));
  MIMIC_ASSIGN_OR_RETURN(result.mapper,
                         FitMapper(result.examples, options_.coupling, options_.rbf, options_.noise_ridge));
  result.profile = MakeProfile(result.mapper, targets);
  result.profile.set_calibration_mode(profile::CALIBRATION_MODE_MODEL_DRIVEN);
  for (const auto& set : result.examples) {
    for (auto& rm : *result.profile.mutable_regions()) {
      if (rm.kind() != ToRegionKind(set.region) || !rm.has_interpolator()) continue;
      // The fitted Y_i and their names, when the fit kept every example.
      if (rm.interpolator().centers_size() == set.x.size()) {
        auto* in = rm.mutable_interpolator();
        in->mutable_targets()->Add(set.y.data(), set.y.data() + set.y.size());
        for (const auto& l : set.labels) in->add_example_labels(l);
      }
    }
  }
  for (int r = 0; r < tracker_->num_regions(); ++r) {
    result.views[r] = tracker_->network(static_cast<FaceRegion>(r)).num_views();
  }
  MIMIC_RETURN_IF_ERROR(ValidateProfile(result.profile).WithContext("calibration produced"));
  return result;
}

profile::Profile Calibrator::MakeProfile(const Mapper& mapper,
                                         const std::vector<CalibrationTarget>& expressions) const {
  profile::Profile p = NewProfile();
  p.set_user_name(options_.user_name.substr(0, kProfileMaxStringBytes));
  p.set_created_by(options_.created_by.substr(0, kProfileMaxStringBytes));
  p.set_created_unix_s(static_cast<uint64_t>(
      std::chrono::duration_cast<std::chrono::seconds>(
          std::chrono::system_clock::now().time_since_epoch())
          .count()));
  const float face_w = static_cast<float>(tracker_->face_window().width);
  p.set_face_width_px(face_w);
  if (!kept_.empty()) {
    p.set_image_width(static_cast<uint32_t>(kept_.front().frame.grey.cols));
    p.set_image_height(static_cast<uint32_t>(kept_.front().frame.grey.rows));
  }
  const RegionTransform origin{0, 0, 1, 0};
  for (int r = 0; r < tracker_->num_regions(); ++r) {
    const auto region = static_cast<FaceRegion>(r);
    const CorrelationNetwork& net = tracker_->network(region);
    if (net.num_views() == 0 || face_w <= 0) continue;
    auto* rm = p.add_regions();
    rm->set_kind(ToRegionKind(region));
    const RegionTransform at = tracker_->PartPrior(region, origin);
    rm->mutable_window()->set_center_x(at.tx / face_w);
    rm->mutable_window()->set_center_y(at.ty / face_w);
    rm->mutable_window()->set_width(net.config().window.width / face_w);
    rm->mutable_window()->set_height(net.config().window.height / face_w);
    rm->set_match_threshold(tracker_->options().theta);
    for (int v = 0; v < net.num_views() && v < kProfileMaxViewsPerRegion; ++v) {
      const View& view = net.view(v);
      auto* pv = rm->add_views();
      pv->set_width(static_cast<uint32_t>(view.size().width));
      pv->set_height(static_cast<uint32_t>(view.size().height));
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
  }
  StoreMapper(mapper, &p);
  for (const auto& e : expressions) {
    auto* ne = p.add_expressions();
    ne->set_name(e.name.substr(0, kProfileMaxStringBytes));
    for (int i = 0; i < kNumControls; ++i) ne->add_motor(e.y[i]);
  }
  return p;
}

}  // namespace mimic
