// Fidelity math: how well one per-frame signal follows another, for
// judging Mimic against the landmark observer (issue 13). Pure functions
// over equal-rate series; a NaN (or ±inf) sample means "not measured in
// that frame" (no face, tracker lost) and drops out of every sum.
//
//   Pearson r = Σ(aᵢ − ā)(bᵢ − b̄) / sqrt(Σ(aᵢ − ā)² Σ(bᵢ − b̄)²)
//     over the frames where both are finite. It is undefined (defined =
//     false, r = 0) with fewer than kMinPairs pairs or when either side is
//     constant over them: a control that never moves has no correlation,
//     and a report counts it as 0.
//   At lag k the pairs are (aᵢ, bᵢ₊ₖ): b lags a (b is the output of a
//   chain fed with a). The best lag over 0..L is the one with the largest
//   r (not |r|: a chain that inverts a signal is wrong, not late).
//   Blinks: the observer's blink frames are those whose mean EAR is under
//   ratio × the clip's median mean EAR (ratio 0.7); Mimic's those whose
//   mean upper lid exceeds 0.5. An event is a maximal run of blink frames.
//   An observed and a produced event match when they overlap after each is
//   widened by the tolerance (±3 frames); matching is one-to-one, greedy in
//   time order. F1 = 2·matched / (observed + produced); 1 when both are
//   empty (nothing to find, nothing made up).
//
// Thread-safety: pure functions of their arguments.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace mimic {

inline constexpr int64_t kMinPairs = 3;

struct Correlation {
  double r = 0;
  int64_t pairs = 0;
  bool defined = false;
};

Correlation Pearson(std::span<const double> a, std::span<const double> b);
// (a[i], b[i + lag]); lag ≥ 0.
Correlation PearsonAtLag(std::span<const double> a, std::span<const double> b, int64_t lag);

struct LaggedCorrelation {
  Correlation correlation;
  int64_t lag = 0;  // frames b lags a
};
LaggedCorrelation BestLagCorrelation(std::span<const double> a, std::span<const double> b,
                                     int64_t max_lag);

// One lag for several signal pairs that went through the same chain: the
// lag in 0..max_lag with the largest mean r (an undefined r counts 0).
int64_t BestJointLag(const std::vector<std::span<const double>>& inputs,
                     const std::vector<std::span<const double>>& outputs, int64_t max_lag);

// The median of the finite values; NaN if there are none.
double FiniteMedian(std::span<const double> x);

// values[i] sampled at times[i] (seconds, increasing), read at each query
// time: the nearest sample within max_gap_s, else NaN.
std::vector<double> SampleNearest(std::span<const double> times, std::span<const double> values,
                                  std::span<const double> query_times, double max_gap_s);

struct Event {
  int64_t first = 0;  // frame indices, inclusive
  int64_t last = 0;
};

// Maximal runs of true.
std::vector<Event> Runs(const std::vector<bool>& on);
// Frames whose mean EAR is below ratio × the median (NaN frames: false).
std::vector<bool> ObserverBlinkFrames(std::span<const double> mean_ear, double ratio = 0.7);
// Frames whose value exceeds threshold (NaN frames: false).
std::vector<bool> FramesAbove(std::span<const double> x, double threshold);

struct EventMatch {
  int64_t observed = 0;
  int64_t produced = 0;
  int64_t matched = 0;
  double precision = 0;  // matched / produced (1 if none produced)
  double recall = 0;     // matched / observed (1 if none observed)
  double f1 = 0;
};
EventMatch MatchEvents(const std::vector<Event>& observed, const std::vector<Event>& produced,
                       int64_t tolerance_frames = 3);

}  // namespace mimic
