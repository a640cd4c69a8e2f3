#include "sender/calib/calibrator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "common/face/face_model.h"
#include "sender/profile/profile_io.h"
#include "sender/profile/profile_tracker.h"
#include "sender/track/pyramid.h"

namespace mimic {
namespace {

// User-driven: a frame whose best score in a region is below this is far
// enough from the region's views to be an example of its own (well below
// the 0.95-0.97 a held expression scores against its own view under noise
// and motion).
constexpr float kFarthestFrameMaxScore = 0.9f;

// Writes each region's fitted Y_i and their names into the profile, when the
// fit kept every example (the profile's centres are then the examples).
void StoreExampleTargets(const std::vector<ExampleSet>& examples, profile::Profile* profile) {
  for (const auto& set : examples) {
    for (auto& rm : *profile->mutable_regions()) {
      if (rm.kind() != ToRegionKind(set.region) || !rm.has_interpolator()) continue;
      if (rm.interpolator().centers_size() != set.x.size()) continue;
      auto* in = rm.mutable_interpolator();
      in->mutable_targets()->Add(set.y.data(), set.y.data() + set.y.size());
      for (const auto& l : set.labels) in->add_example_labels(l);
    }
  }
}

}  // namespace

RegionTransform CalibrationFrame::At(int r) const {
  RegionTransform t = state.regions[r].transform;
  if (crop_origin) {
    t.tx -= static_cast<float>(crop_origin->x);
    t.ty -= static_cast<float>(crop_origin->y);
  }
  return t;
}

FaceCrop KeptCrop(const CalibrationFrame& f, const Tracker& tracker) {
  if (!f.crop_origin) return CropAroundRegions(f.frame.grey, f.state, tracker);
  // Cropped by CropAroundRegions when kept, with the regions it had then.
  return CropAlreadyCut(f.frame.grey, *f.crop_origin, f.state, tracker);
}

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

void Calibrator::SetLandmarks(const std::optional<Landmarks>& landmarks) {
  if (last_use_ == FrameUse::kKept && !kept_.empty()) kept_.back().landmarks = landmarks;
}

Status Calibrator::AddFrame(const Frame& frame, int label, bool keep) {
  MIMIC_CHECK(tracker_ != nullptr);
  ++seen_;
  MIMIC_ASSIGN_OR_RETURN(PerceptualState state, tracker_->Process(frame));
  last_state_ = state;
  std::array<int, kNumFaceRegions> view_count{};
  // Before the first face the tracker has no networks to count views of.
  for (int r = 0; r < tracker_->num_regions() && tracker_->initialized(); ++r) {
    view_count[r] = tracker_->network(static_cast<FaceRegion>(r)).num_views();
  }
  if (!state.face_found) {
    ++lost_;
    last_use_ = FrameUse::kNoFace;
    return Status::Ok();
  }
  if (state.confidence < options_.min_keep_confidence) {
    ++low_confidence_;
    last_use_ = FrameUse::kLowConfidence;
    return Status::Ok();
  }
  for (int r = 0; r < tracker_->num_regions(); ++r) {
    const auto region = static_cast<FaceRegion>(r);
    if (!WindowInImage(state.StateOf(region).transform,
                       tracker_->network(region).config().window, frame.grey.size())) {
      ++outside_;
      last_use_ = FrameUse::kOutsideImage;
      return Status::Ok();
    }
  }
  last_use_ = keep ? FrameUse::kKept : FrameUse::kNotAsked;
  if (!keep) return Status::Ok();
  CalibrationFrame f;
  f.frame = frame;
  f.frame.colour.release();  // nothing reads a kept frame's colour
  FaceCrop crop;
  if (options_.crop_frames) crop = CropAroundRegions(frame.grey, state, *tracker_);
  if (!crop.grey.empty()) {
    f.frame.grey = crop.grey;
    f.crop_origin = crop.origin;
  } else {
    f.frame.grey = frame.grey.clone();  // the source may reuse its buffer
  }
  f.state = std::move(state);
  f.label = label;
  f.view_count = view_count;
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
      const NetworkResult res = net.ScoresAt(pyramid, f.At(r));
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
  StoreExampleTargets(result.examples, &result.profile);
  for (int r = 0; r < tracker_->num_regions(); ++r) {
    result.views[r] = tracker_->network(static_cast<FaceRegion>(r)).num_views();
  }
  MIMIC_RETURN_IF_ERROR(ValidateProfile(result.profile).WithContext("calibration produced"));
  return result;
}

StatusOr<CalibrationResult> Calibrator::FinishUserDriven(const ProgressFn& progress) {
  const FaceModel model;
  return FinishUserDriven(MuscleFieldsFromModel(model), progress);
}

StatusOr<CalibrationResult> Calibrator::FinishUserDriven(const MuscleFields& fields,
                                                         const ProgressFn& progress) {
  if (kept_.size() < 2) {
    return InvalidArgument("user-driven calibration: " + std::to_string(kept_.size()) +
                           " frames with a tracked face (" + std::to_string(seen_) + " seen, " +
                           std::to_string(lost_) + " without a face); need a neutral frame and "
                           "expressions");
  }
  if (options_.crop_frames) {
    return InvalidArgument("user-driven calibration needs whole frames (crop_frames off)");
  }
  const int regions = tracker_->num_regions();
  // Which kept frame each view was cut from.
  struct Source {
    FaceRegion region;
    int view;
    int frame;
  };
  std::vector<Source> sources;
  std::vector<int> source_frames;
  for (int r = 0; r < regions; ++r) {
    const auto region = static_cast<FaceRegion>(r);
    if (RegionOutputs(region, options_.coupling).empty()) continue;
    const int n = tracker_->network(region).num_views();
    int f = 0;
    for (int v = 0; v < n; ++v) {
      while (f < static_cast<int>(kept_.size()) && kept_[f].view_count[r] <= v) ++f;
      if (f == static_cast<int>(kept_.size())) break;  // cut from a frame not kept
      sources.push_back({region, v, f});
      source_frames.push_back(f);
    }
  }
  // At most one extra flow per region (below).
  const int64_t total = static_cast<int64_t>(kept_.size() + source_frames.size() + regions);

  CalibrationResult result;
  result.rescored = Rescore([&](int64_t done, int64_t) {
    if (progress) progress(done, total);
  });
  // The kept frame farthest from every view of a region (lowest best score)
  // is an example too, when it is clearly apart from them: at theta = 0.7 a
  // real eye closing can stay above theta in the eye windows (0.80-0.86 on
  // franck.mp4), so no view is cut for it, and with views alone the eyes
  // would only ever map to their neutral example.
  for (int r = 0; r < regions; ++r) {
    const auto region = static_cast<FaceRegion>(r);
    const int dim = tracker_->network(region).num_views();
    if (RegionOutputs(region, options_.coupling).empty() || dim == 0) continue;
    int farthest = -1;
    float lowest = kFarthestFrameMaxScore;
    for (size_t f = 1; f < result.rescored.size(); ++f) {
      const Eigen::VectorXf& x = result.rescored[f].x[r];
      if (x.size() != dim || !x.allFinite()) continue;
      if (x.maxCoeff() < lowest) {
        lowest = x.maxCoeff();
        farthest = static_cast<int>(f);
      }
    }
    if (farthest < 0) continue;
    const bool is_source = std::any_of(sources.begin(), sources.end(), [&](const Source& s) {
      return s.region == region && s.frame == farthest;
    });
    if (is_source) continue;
    sources.push_back({region, -1, farthest});
    source_frames.push_back(farthest);
  }
  std::sort(source_frames.begin(), source_frames.end());
  source_frames.erase(std::unique(source_frames.begin(), source_frames.end()), source_frames.end());

  // Canonical frame: the face window (with a margin for the jaw and the
  // flow's border), centre = face centre. Regions sit at their priors.
  const cv::Size face = tracker_->face_window();
  const cv::Size canon(static_cast<int>(std::lround(face.width * 1.3)),
                       static_cast<int>(std::lround(face.height * 1.3)));
  const Eigen::Vector2f centre(0.5f * (canon.width - 1), 0.5f * (canon.height - 1));
  const RegionTransform origin{0, 0, 1, 0};
  const auto window_of = [&](FaceRegion region) {
    const RegionTransform at = tracker_->PartPrior(region, origin);
    const cv::Size w = tracker_->network(region).config().window;
    return cv::Rect2f(centre.x() + at.tx - 0.5f * w.width, centre.y() + at.ty - 0.5f * w.height,
                      static_cast<float>(w.width), static_cast<float>(w.height));
  };
  const RegionTransform le = tracker_->PartPrior(FaceRegion::kLeftEye, origin);
  const RegionTransform re = tracker_->PartPrior(FaceRegion::kRightEye, origin);
  MIMIC_ASSIGN_OR_RETURN(
      ModelProjection projection,
      AlignOnEyes(fields.rest, centre + Eigen::Vector2f(le.tx, le.ty),
                  centre + Eigen::Vector2f(re.tx, re.ty)));
  const MuscleBasis basis = ProjectMuscleFields(fields, projection);

  const CalibrationFrame& neutral = kept_.front();
  const cv::Mat neutral_canon = CanonicalFace(neutral.frame.grey, neutral.state.face, canon);
  // Per source frame: the raw flow from the neutral frame and the same
  // flow checked against the backward one (pixels that fail are NaN).
  std::vector<cv::Mat> flows(kept_.size()), checked(kept_.size()), views_canon(kept_.size());
  for (size_t k = 0; k < source_frames.size(); ++k) {
    const int i = source_frames[k];
    const cv::Mat& view_canon = views_canon[i] =
        CanonicalFace(kept_[i].frame.grey, kept_[i].state.face, canon);
    flows[i] = DenseFlow(neutral_canon, view_canon);
    checked[i] = ConsistentFlow(flows[i], DenseFlow(view_canon, neutral_canon),
                                options_.consistency);
    if (progress) progress(static_cast<int64_t>(kept_.size() + k + 1), total);
  }

  for (int r = 0; r < regions; ++r) {
    const auto region = static_cast<FaceRegion>(r);
    const std::vector<int> outputs = RegionOutputs(region, options_.coupling);
    const int dim = tracker_->network(region).num_views();
    if (outputs.empty() || dim == 0) continue;
    const cv::Rect2f window = region == FaceRegion::kFace
                                  ? cv::Rect2f(centre.x() - 0.5f * face.width,
                                               centre.y() - 0.5f * face.height,
                                               static_cast<float>(face.width),
                                               static_cast<float>(face.height))
                                  : window_of(region);
    ExampleSet set;
    set.region = region;
    set.outputs = outputs;
    std::vector<Eigen::VectorXf> xs, ys;
    for (const Source& s : sources) {
      if (s.region != region) continue;
      const Eigen::VectorXf& x = result.rescored[s.frame].x[r];
      if (x.size() != dim || !x.allFinite()) continue;
      Eigen::VectorXf y = Eigen::VectorXf::Zero(static_cast<int>(outputs.size()));
      if (s.frame != 0) {
        const cv::Mat& flow = options_.flow_consistency[r] ? checked[s.frame] : flows[s.frame];
        // Orbicularis oculi is not fitted (it stays 0), as the landmark
        // teacher leaves it out: its motion duplicates the lid's, and the
        // lid's dark lash band sliding over the eye reads as a squeeze.
        std::vector<int> fitted;
        for (int o : outputs) {
          if (o != kOrbicularisOculiL && o != kOrbicularisOculiR) fitted.push_back(o);
        }
        // A fit of `fitted` into its places among `outputs`.
        auto place = [&](const Eigen::VectorXf& fit, Eigen::VectorXf* into) {
          for (size_t f = 0; f < fitted.size(); ++f) {
            const auto at = std::find(outputs.begin(), outputs.end(), fitted[f]) - outputs.begin();
            (*into)(static_cast<int>(at)) = fit(static_cast<int>(f));
          }
        };
        auto fit = FitActivations(basis, flow, window, fitted);
        if (!fit.ok()) {
          return fit.status().WithContext(std::string("user-driven fit, region ") +
                                          FaceRegionName(region));
        }
        place(*fit, &y);
        // Model-guided flow, for the jaw: the fit predicts the dense
        // motion, and DIS guided by it (both ways) follows the fast chin
        // that the check drops from the unguided flow (actor, widest jaw
        // view: 0.36 unguided, 0.53 guided, truth 1.0).
        // The same for a lid: a blink moves the lid further than the
        // unguided flow follows.
        const auto jaw = std::find(outputs.begin(), outputs.end(), static_cast<int>(kJawOpen));
        std::vector<size_t> lids;
        for (size_t o = 0; o < outputs.size(); ++o) {
          if (outputs[o] == kUpperEyelidL || outputs[o] == kUpperEyelidR) lids.push_back(o);
        }
        const bool checked_flow = options_.flow_consistency[r];
        const bool guide_jaw = checked_flow && jaw != outputs.end();
        const bool guide = guide_jaw || !lids.empty();
        Eigen::VectorXf guided = y;
        for (int it = 0; guide && it < options_.guided_flow_iterations; ++it) {
          const cv::Mat& view_canon = views_canon[s.frame];
          const cv::Mat forward = DenseFlowFrom(
              neutral_canon, view_canon, PredictedFlow(basis, outputs, guided, canon, false));
          cv::Mat guided_flow = forward;
          if (checked_flow) {
            const cv::Mat backward = DenseFlowFrom(
                view_canon, neutral_canon, PredictedFlow(basis, outputs, guided, canon, true));
            guided_flow = ConsistentFlow(forward, backward, options_.consistency);
          }
          auto refit = FitActivations(basis, guided_flow, window, fitted);
          if (!refit.ok()) {
            return refit.status().WithContext(std::string("user-driven guided fit, region ") +
                                              FaceRegionName(region));
          }
          place(*refit, &guided);
        }
        for (size_t o : lids) y(static_cast<int>(o)) = guided(static_cast<int>(o));
        // Only the jaw is taken from the guided fit: the warp also moves
        // the lips' crease and teeth shading, and the guided fit reads them
        // as mouth-shape controls (actor: mentalis 0.65, orbicularis oris
        // 0.77 on the jaw-only view). Refitting those with the jaw held at
        // its guided value is worse still (the checked unguided flow has no
        // chin, so they make up for it), so they keep the first fit.
        if (guide_jaw) y(static_cast<int>(jaw - outputs.begin())) = guided(jaw - outputs.begin());
      }
      xs.push_back(x);
      ys.push_back(y);
      UserDrivenView uv;
      uv.region = region;
      uv.view = s.view;
      uv.frame = s.frame;
      for (size_t o = 0; o < outputs.size(); ++o) uv.y[outputs[o]] = y(static_cast<int>(o));
      result.user_views.push_back(uv);
      char label[48];
      if (s.view >= 0) {
        std::snprintf(label, sizeof(label), "view%d@%.2fs", s.view,
                      kept_[s.frame].frame.capture_time * 1e-6);
      } else {
        std::snprintf(label, sizeof(label), "farthest@%.2fs",
                      kept_[s.frame].frame.capture_time * 1e-6);
      }
      set.labels.push_back(label);
    }
    if (xs.empty()) continue;
    set.x.resize(static_cast<int>(xs.size()), dim);
    set.y.resize(static_cast<int>(xs.size()), static_cast<int>(outputs.size()));
    for (size_t i = 0; i < xs.size(); ++i) {
      set.x.row(static_cast<int>(i)) = xs[i].transpose();
      set.y.row(static_cast<int>(i)) = ys[i].transpose();
    }
    set.noise_rms = ScoreNoise(result.rescored, r, dim);
    result.examples.push_back(std::move(set));
  }
  if (result.examples.empty()) {
    return InvalidArgument("user-driven calibration: no region has views");
  }
  MIMIC_ASSIGN_OR_RETURN(result.mapper, FitMapper(result.examples, options_.coupling, options_.rbf,
                                                  options_.noise_ridge));
  result.profile = MakeProfile(result.mapper, {});
  result.profile.set_calibration_mode(profile::CALIBRATION_MODE_USER_DRIVEN);
  StoreExampleTargets(result.examples, &result.profile);
  for (int r = 0; r < regions; ++r) {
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
      AppendView(net, v, rm);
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
