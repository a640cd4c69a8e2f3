#include "sender/learn/online_learner.h"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>

#include "common/base/log.h"
#include "common/base/thread_priority.h"
#include "sender/calib/calibrator.h"
#include "sender/calib/linear_readout.h"
#include "sender/observe/landmark_detector.h"
#include "sender/track/pyramid.h"
#include "sender/track/tracker.h"

namespace mimic {
namespace {

struct Job {
  FaceCrop crop;
  int64_t frame_index = 0;
};

struct Candidate {
  int64_t serial = 0;  // trusted-sample count when it was seen
  Eigen::VectorXf label;
};

}  // namespace

struct OnlineLearner::Impl {
  OnlineLearnerOptions options;
  Coupling coupling = Coupling::kDecoupled;
  LandmarkTeacher teacher;
  std::unique_ptr<LandmarkDetector> detector;
  int regions = 0;
  std::array<std::unique_ptr<CorrelationNetwork>, kNumFaceRegions> networks;
  std::array<std::vector<int>, kNumFaceRegions> outputs;
  std::array<std::vector<Eigen::VectorXf>, kNumFaceRegions> view_labels;
  std::array<std::deque<Candidate>, kNumFaceRegions> candidates;
  std::array<int64_t, kNumFaceRegions> last_view_serial{};
  // Per region, the best score under which a frame is unusual: the
  // clustering threshold, or the calibration's 5th percentile of best
  // scores where that is higher (real mouths score 0.9+ on their own
  // views; a mouth opened wider than ever calibrated scores 0.8, above
  // the clustering's 0.7 — cap13).
  std::array<float, kNumFaceRegions> novel_below{};
  std::vector<RegionInterpolator> interpolators;
  SampleStore store;
  int64_t serial = 0;
  int64_t since_refit = 0;
  ImagePyramid pyramid;

  // Shared with the frame loop.
  mutable std::mutex mu;
  std::condition_variable wake, idle;
  std::deque<Job> queue;
  bool busy = false;
  bool stop = false;
  std::optional<LearnedUpdate> pending;
  std::optional<TaughtFit> latest;
  OnlineLearnerStats stats;
  std::thread worker;

  Impl(const OnlineLearnerOptions& o, LandmarkTeacher t)
      : options(o), teacher(std::move(t)), store(o.store_capacity) {}

  int Levels() const {
    int levels = 1;
    for (int r = 0; r < regions; ++r) {
      if (networks[r]) levels = std::max(levels, networks[r]->levels_needed());
    }
    return levels;
  }

  void Score(LabelledSample* s, int only = -1) {
    pyramid.Build(s->crop.grey, Levels());
    for (int r = 0; r < regions; ++r) {
      if ((only >= 0 && r != only) || !networks[r] || !s->crop.valid[r]) continue;
      const NetworkResult res = networks[r]->ScoresAt(pyramid, s->crop.where[r]);
      s->x[r] = res.valid ? res.x : Eigen::VectorXf();
    }
  }

  RegionInterpolator* InterpolatorOf(int r) {
    for (auto& i : interpolators) {
      if (static_cast<int>(i.region) == r) return &i;
    }
    return nullptr;
  }

  // Refits region r's read-out over the store; false if it could not be.
  bool Refit(int r) {
    // The face region reads head yaw and pitch, whose few-hundredths-of-a-
    // radian signal the refits only made noisier (cap13: 0.55 → 0.14).
    if (r == static_cast<int>(FaceRegion::kFace)) return false;
    RegionInterpolator* interp = InterpolatorOf(r);
    if (interp == nullptr || !networks[r]) return false;
    const int dim = networks[r]->num_views();
    std::vector<const LabelledSample*> rows;
    for (const auto& s : store.samples()) {
      if (s.x[r].size() == dim && s.x[r].allFinite()) rows.push_back(&s);
    }
    if (static_cast<int>(rows.size()) < 2 * (dim + 1)) return false;
    RowMatrixXf x(static_cast<int>(rows.size()), dim);
    RowMatrixXf y(static_cast<int>(rows.size()), static_cast<int>(interp->outputs.size()));
    for (size_t k = 0; k < rows.size(); ++k) {
      x.row(static_cast<int>(k)) = rows[k]->x[r].transpose();
      y.row(static_cast<int>(k)) = RestrictToOutputs(rows[k]->label, interp->outputs).transpose();
    }
    StatusOr<Rbf> fit = FitLinearReadout(x, y, options.ridge, options.max_gain);
    if (!fit.ok()) return false;
    interp->rbf = std::move(fit).value();
    return true;
  }

  // Region r: is this sample a new expression, supported by recent ones?
  bool Novel(int r, const LabelledSample& s) {
    // The face region's views place every part's window: a view added to
    // it mid-call moves the face transform the parts hang from (on cap13
    // that broke the mouth's read-out: jaw 0.81 → 0.39), so it only refits.
    if (r == static_cast<int>(FaceRegion::kFace)) return false;
    if (!networks[r] || s.x[r].size() == 0 || outputs[r].empty()) return false;
    if (networks[r]->num_views() >= options.max_views) return false;
    if (s.x[r].maxCoeff() >= novel_below[r]) return false;
    const float far = options.view_distance;
    const float radius = options.support_radius;
    const Eigen::VectorXf label = RestrictToOutputs(s.label, outputs[r]);
    float d = std::numeric_limits<float>::max();
    for (const auto& v : view_labels[r]) d = std::min(d, (label - v).norm());
    if (d <= far) return false;
    auto& c = candidates[r];
    while (!c.empty() && c.front().serial < serial - options.support_window) c.pop_front();
    int support = 0;
    for (const auto& other : c) support += (other.label - label).norm() <= radius;
    c.push_back({serial, label});
    if (support < options.min_support) return false;
    if (serial - last_view_serial[r] < options.cooldown && last_view_serial[r] > 0) return false;
    return true;
  }

  // The worker's job for one crop; returns the update to publish, if any.
  std::optional<LearnedUpdate> Process(Job job) {
    const std::optional<Landmarks> landmarks = DetectInCrop(*detector, job.crop);
    if (!landmarks) {
      Count([](OnlineLearnerStats& s) { ++s.untrusted; });
      return std::nullopt;
    }
    const TeacherFit fit = teacher.Fit(*landmarks);
    if (!fit.trusted) {
      Count([](OnlineLearnerStats& s) { ++s.untrusted; });
      return std::nullopt;
    }
    {
      std::lock_guard<std::mutex> lock(mu);
      latest = TaughtFit{job.frame_index, fit.y};
    }
    LabelledSample sample;
    sample.crop = std::move(job.crop);
    sample.label = fit.y;
    sample.frame_index = job.frame_index;
    Score(&sample);
    ++serial;
    ++since_refit;
    std::array<bool, kNumFaceRegions> changed{};
    bool refitted = false;
    for (int r = 0; r < regions; ++r) {
      if (!Novel(r, sample)) continue;
      auto grown = std::make_unique<CorrelationNetwork>(*networks[r]);
      pyramid.Build(sample.crop.grey, Levels());
      grown->AddView(pyramid, sample.crop.where[r]);
      networks[r] = std::move(grown);
      view_labels[r].push_back(RestrictToOutputs(sample.label, outputs[r]));
      candidates[r].clear();
      last_view_serial[r] = serial;
      Score(&sample, r);
      for (auto& s : store.samples()) Score(&s, r);
      changed[r] = true;
      Count([r](OnlineLearnerStats& s) { ++s.views_added[r]; });
      refitted |= Refit(r);
    }
    store.Add(std::move(sample));
    if (since_refit >= options.refit_every) {
      since_refit = 0;
      for (int r = 0; r < regions; ++r) refitted |= Refit(r);
    }
    const int size = store.size();
    Count([size](OnlineLearnerStats& s) {
      ++s.labelled;
      s.store_size = size;
    });
    if (!refitted && std::none_of(changed.begin(), changed.end(), [](bool b) { return b; })) {
      return std::nullopt;
    }
    StatusOr<Mapper> mapper = Mapper::Create(coupling, interpolators);
    if (!mapper.ok()) {
      MIMIC_LOG_WARN("online views: %s", mapper.status().ToString().c_str());
      return std::nullopt;
    }
    LearnedUpdate update;
    update.mapper = std::move(mapper).value();
    for (int r = 0; r < regions; ++r) {
      if (changed[r]) update.networks[r] = std::make_unique<CorrelationNetwork>(*networks[r]);
    }
    Count([](OnlineLearnerStats& s) { ++s.refits; });
    return update;
  }

  template <typename F>
  void Count(F f) {
    std::lock_guard<std::mutex> lock(mu);
    f(stats);
  }

  void Publish(std::optional<LearnedUpdate> update) {
    if (!update) return;
    std::lock_guard<std::mutex> lock(mu);
    if (pending) {
      // An update not yet applied: keep its networks where this one
      // changes none (the new mapper reads both).
      for (int r = 0; r < kNumFaceRegions; ++r) {
        if (!update->networks[r]) update->networks[r] = std::move(pending->networks[r]);
      }
    }
    pending = std::move(update);
  }

  void Run() {
    std::unique_lock<std::mutex> lock(mu);
    for (;;) {
      wake.wait(lock, [&] { return stop || !queue.empty(); });
      if (stop) return;
      Job job = std::move(queue.front());
      queue.pop_front();
      busy = true;
      lock.unlock();
      Publish(Process(std::move(job)));
      lock.lock();
      busy = false;
      if (queue.empty()) idle.notify_all();
    }
  }
};

StatusOr<std::unique_ptr<OnlineLearner>> OnlineLearner::Create(
    const Calibrator& calibrator, const CalibrationResult& result, const Tracker& tracker,
    const Mapper& mapper, std::unique_ptr<LandmarkDetector> detector,
    const OnlineLearnerOptions& options) {
  if (!result.teacher || result.taught.size() != calibrator.kept().size()) {
    return InvalidArgument("online views need a landmark-taught calibration");
  }
  if (!detector) return InvalidArgument("online views need a landmark detector");
  if (!tracker.initialized()) return InvalidArgument("online views: the tracker has not found the face yet");
  auto impl = std::make_unique<Impl>(options, *result.teacher);
  impl->coupling = mapper.coupling();
  impl->detector = std::move(detector);
  impl->regions = tracker.num_regions();
  impl->interpolators = mapper.regions();
  impl->view_labels = result.view_labels;
  for (int r = 0; r < impl->regions; ++r) {
    const auto region = static_cast<FaceRegion>(r);
    impl->networks[r] = std::make_unique<CorrelationNetwork>(tracker.network(region));
    if (mapper.Find(region) != nullptr) impl->outputs[r] = mapper.Find(region)->outputs;
  }
  const auto& kept = calibrator.kept();
  for (size_t i = 0; i < kept.size(); ++i) {
    if (!result.taught[i].trusted) continue;
    LabelledSample s;
    s.crop = KeptCrop(kept[i], tracker);
    if (s.crop.grey.empty()) continue;
    s.label = result.taught[i].y;
    s.frame_index = kept[i].frame.index;
    if (i < result.rescored.size()) s.x = result.rescored[i].x;
    impl->store.Add(std::move(s));
  }
  impl->stats.store_size = impl->store.size();
  for (int r = 0; r < impl->regions; ++r) {
    std::vector<float> best;
    for (const auto& s : impl->store.samples()) {
      if (s.x[r].size() > 0) best.push_back(s.x[r].maxCoeff());
    }
    impl->novel_below[r] = options.theta;
    if (best.size() >= 20) {
      auto at = best.begin() + static_cast<long>(best.size() / 20);
      std::nth_element(best.begin(), at, best.end());
      impl->novel_below[r] = std::max(options.theta, *at);
    }
  }
  std::unique_ptr<OnlineLearner> learner(new OnlineLearner(std::move(impl)));
  if (options.threaded) {
    Impl* p = learner->impl_.get();
    p->worker = std::thread([p] {
      LowerThisThreadPriority();
      p->Run();
    });
  }
  return learner;
}

OnlineLearner::OnlineLearner(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

OnlineLearner::~OnlineLearner() {
  if (impl_->worker.joinable()) {
    {
      std::lock_guard<std::mutex> lock(impl_->mu);
      impl_->stop = true;
    }
    impl_->wake.notify_all();
    impl_->worker.join();
  }
}

void OnlineLearner::Offer(const Frame& frame, const PerceptualState& state,
                          const Tracker& tracker) {
  if (!state.face_found) return;
  ++since_sample_;
  bool low = false;
  for (int r = 0; r < tracker.num_regions(); ++r) {
    low |= state.x[r].size() > 0 && state.regions[r].best_score < impl_->novel_below[r];
  }
  const int every = low ? impl_->options.low_sample_every : impl_->options.sample_every;
  if (since_sample_ < every) return;
  since_sample_ = 0;
  Job job;
  job.crop = CropAroundRegions(frame.grey, state, tracker);
  job.frame_index = frame.index;
  if (job.crop.grey.empty()) return;
  if (!impl_->options.threaded) {
    impl_->Count([](OnlineLearnerStats& s) { ++s.offered; });
    impl_->Publish(impl_->Process(std::move(job)));
    return;
  }
  {
    std::lock_guard<std::mutex> lock(impl_->mu);
    ++impl_->stats.offered;
    if (impl_->queue.size() >= 2) {
      ++impl_->stats.dropped_busy;
      return;
    }
    impl_->queue.push_back(std::move(job));
  }
  impl_->wake.notify_one();
}

bool OnlineLearner::Apply(Tracker* tracker, Mapper* mapper) {
  std::optional<LearnedUpdate> update;
  {
    std::lock_guard<std::mutex> lock(impl_->mu);
    if (!impl_->pending) return false;
    update = std::move(impl_->pending);
    impl_->pending.reset();
    ++impl_->stats.updates_applied;
  }
  for (int r = 0; r < kNumFaceRegions; ++r) {
    if (update->networks[r]) {
      tracker->ReplaceNetwork(static_cast<FaceRegion>(r), std::move(update->networks[r]));
    }
  }
  *mapper = std::move(update->mapper);
  return true;
}

void OnlineLearner::Drain() {
  if (!impl_->worker.joinable()) return;
  std::unique_lock<std::mutex> lock(impl_->mu);
  impl_->idle.wait(lock, [&] { return impl_->queue.empty() && !impl_->busy; });
}

std::optional<TaughtFit> OnlineLearner::LatestFit() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  return impl_->latest;
}

OnlineLearnerStats OnlineLearner::stats() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  return impl_->stats;
}

}  // namespace mimic
