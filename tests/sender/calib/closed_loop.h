// Closed-loop harness: calibrate on one synthetic clip, then run a
// different clip through tracker + mapper and compare Y with the truth the
// actor rendered. Shared by the closed-loop tests and the accuracy report
// tool.
#pragma once

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sender/calib/calibrator.h"
#include "sender/calib/session.h"
#include "sender/capture/source.h"

namespace mimic::testing {

// Pearson correlation; 0 when either series is constant.
inline double Correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const size_t n = a.size();
  if (n < 2 || b.size() != n) return 0;
  double ma = 0, mb = 0;
  for (size_t i = 0; i < n; ++i) {
    ma += a[i];
    mb += b[i];
  }
  ma /= n;
  mb /= n;
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < n; ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0;
}

// Smooth 0 → 1 over [0, 1].
inline float SmoothStep(float t) {
  t = std::fmin(std::fmax(t, 0.0f), 1.0f);
  return t * t * (3 - 2 * t);
}

struct CalibrationRun {
  std::unique_ptr<Calibrator> calibrator;
  CalibrationResult result;
};

// Feeds every frame of `source` to a new Calibrator, labelled with
// session.LabelFor(frame time), and finishes model-driven.
inline StatusOr<CalibrationRun> CalibrateModelDriven(Source& source,
                                                     const ModelDrivenSession& session,
                                                     const CalibratorOptions& options) {
  CalibrationRun run;
  MIMIC_ASSIGN_OR_RETURN(run.calibrator, Calibrator::Create(options));
  while (!source.AtEnd()) {
    MIMIC_ASSIGN_OR_RETURN(Frame frame, source.Next());
    const double t = frame.capture_time * 1e-6;
    MIMIC_RETURN_IF_ERROR(run.calibrator->AddFrame(frame, session.LabelFor(t)));
  }
  MIMIC_ASSIGN_OR_RETURN(run.result, run.calibrator->FinishModelDriven(session.targets()));
  return run;
}

struct LoopStats {
  int frames = 0;
  int lost = 0;
  double rmse = 0;                        // over all face controls and frames
  std::array<double, kNumMuscles> control_rmse{};
  std::vector<std::vector<double>> truth, estimate;  // [control][frame]
  double CorrelationOf(int control) const { return Correlation(truth[control], estimate[control]); }
};

// Runs `source` through `tracker` (learning off) and `mapper`; a frame
// where the face is lost holds the previous estimate (as the sender does)
// and counts as lost.
inline StatusOr<LoopStats> RunClosedLoop(Source& source, Tracker& tracker, const Mapper& mapper) {
  tracker.set_learning(false);
  LoopStats s;
  s.truth.assign(kNumMuscles, {});
  s.estimate.assign(kNumMuscles, {});
  MotorVector y = NeutralMotorVector();
  double sum = 0;
  while (!source.AtEnd()) {
    MIMIC_ASSIGN_OR_RETURN(Frame frame, source.Next());
    if (!frame.truth) return InvalidArgument("closed loop needs a source with ground truth");
    MIMIC_ASSIGN_OR_RETURN(PerceptualState state, tracker.Process(frame));
    const Status st = mapper.Map(state, &y);
    if (st.code() == StatusCode::kUnavailable) {
      ++s.lost;
    } else {
      MIMIC_RETURN_IF_ERROR(st);
    }
    ++s.frames;
    for (int c = 0; c < kNumMuscles; ++c) {
      const double e = y[c] - frame.truth->y[c];
      s.control_rmse[c] += e * e;
      sum += e * e;
      s.truth[c].push_back(frame.truth->y[c]);
      s.estimate[c].push_back(y[c]);
    }
  }
  if (s.frames == 0) return InvalidArgument("closed loop: empty clip");
  s.rmse = std::sqrt(sum / (static_cast<double>(s.frames) * kNumMuscles));
  for (auto& v : s.control_rmse) v = std::sqrt(v / s.frames);
  return s;
}

inline void PrintStats(const char* title, const LoopStats& s, const std::vector<int>& controls) {
  std::printf("%s: %d frames, %d lost, activation RMSE %.4f\n", title, s.frames, s.lost, s.rmse);
  for (int c : controls) {
    std::printf("  %-28.*s rmse %.4f  corr %.3f\n", static_cast<int>(Info(c).name.size()),
                Info(c).name.data(), s.control_rmse[c], s.CorrelationOf(c));
  }
}

}  // namespace mimic::testing
