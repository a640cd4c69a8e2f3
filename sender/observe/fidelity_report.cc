#include "sender/observe/fidelity_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <span>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "common/base/file.h"
#include "sender/observe/fidelity.h"

namespace mimic {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using Series = std::vector<double>;

// Element-wise mean of columns; NaN where any is NaN.
Series Mean(const std::vector<const Series*>& columns, double sign = 1.0) {
  Series out(columns.front()->size(), 0.0);
  for (const Series* c : columns)
    for (size_t i = 0; i < out.size(); ++i) out[i] += (*c)[i];
  for (double& v : out) v = sign * v / static_cast<double>(columns.size());
  return out;
}

StatusOr<std::vector<const Series*>> RequireAll(const CsvTable& t,
                                                const std::vector<std::string>& names) {
  std::vector<const Series*> out;
  for (const std::string& n : names) {
    MIMIC_ASSIGN_OR_RETURN(const Series* c, t.Require(n));
    out.push_back(c);
  }
  return out;
}

// Median frame interval of a time column, seconds; 0 if it has none.
double MedianInterval(const Series& t) {
  Series d;
  for (size_t i = 1; i < t.size(); ++i)
    if (std::isfinite(t[i]) && std::isfinite(t[i - 1]) && t[i] > t[i - 1]) d.push_back(t[i] - t[i - 1]);
  const double m = FiniteMedian(d);
  return std::isfinite(m) ? m : 0.0;
}

std::string CorrelationNote(const Correlation& c, const std::string& what) {
  char buf[160];
  if (!c.defined) {
    std::snprintf(buf, sizeof buf, "%s; undefined (a side constant or < %lld frames), counted 0; %lld frames",
                  what.c_str(), static_cast<long long>(kMinPairs), static_cast<long long>(c.pairs));
  } else {
    std::snprintf(buf, sizeof buf, "%s; %lld frames", what.c_str(), static_cast<long long>(c.pairs));
  }
  return buf;
}

FidelityMeasure CorrelationMeasure(const std::string& name, const Correlation& c,
                                   const std::string& what) {
  return {name, c.defined ? c.r : 0.0, "r", CorrelationNote(c, what)};
}

// Two sides' blink events matched as a measure: the F1, noted with how
// many blinks each side had ("<n> <observed>, <n> <produced>, ...").
FidelityMeasure BlinkMeasure(const std::string& name, const EventMatch& m, const char* observed,
                             const char* produced, int64_t tolerance_frames,
                             const std::string& suffix = "") {
  char note[200];
  std::snprintf(note, sizeof note, "%lld %s, %lld %s, %lld matched (+-%lld frames)%s",
                static_cast<long long>(m.observed), observed, static_cast<long long>(m.produced),
                produced, static_cast<long long>(m.matched),
                static_cast<long long>(tolerance_frames), suffix.c_str());
  return {name, m.f1, "F1", note};
}

// For each of `query`'s frame indices, the row of `rows` with the same
// index (the last, if several), or -1; a non-finite index matches nothing.
std::vector<std::ptrdiff_t> JoinByFrame(const Series& query, const Series& rows) {
  std::unordered_map<int64_t, std::ptrdiff_t> row_of_frame;
  for (size_t i = 0; i < rows.size(); ++i) {
    if (std::isfinite(rows[i]))
      row_of_frame[static_cast<int64_t>(rows[i])] = static_cast<std::ptrdiff_t>(i);
  }
  std::vector<std::ptrdiff_t> out(query.size(), -1);
  for (size_t i = 0; i < query.size(); ++i) {
    if (!std::isfinite(query[i])) continue;
    const auto it = row_of_frame.find(static_cast<int64_t>(query[i]));
    if (it != row_of_frame.end()) out[i] = it->second;
  }
  return out;
}

// The observer's signals the measures read, in one table's frame order.
struct ObserverColumns {
  const Series* frame;
  const Series* time;
  const Series* mouth_open;
  const Series* mouth_width;
  Series ear;  // mean of both eyes
  Series brow;
  const Series* roll;
  const Series* yaw;
};

StatusOr<ObserverColumns> ReadObserver(const CsvTable& t) {
  ObserverColumns c;
  MIMIC_ASSIGN_OR_RETURN(c.frame, t.Require("frame"));
  MIMIC_ASSIGN_OR_RETURN(c.time, t.Require("time_s"));
  MIMIC_ASSIGN_OR_RETURN(c.mouth_open, t.Require("mouth_open"));
  MIMIC_ASSIGN_OR_RETURN(c.mouth_width, t.Require("mouth_width"));
  MIMIC_ASSIGN_OR_RETURN(auto ears, RequireAll(t, {"ear_l", "ear_r"}));
  MIMIC_ASSIGN_OR_RETURN(auto brows, RequireAll(t, {"brow_l", "brow_r"}));
  MIMIC_ASSIGN_OR_RETURN(c.roll, t.Require("roll"));
  MIMIC_ASSIGN_OR_RETURN(c.yaw, t.Require("yaw"));
  c.ear = Mean(ears);
  c.brow = Mean(brows);
  return c;
}

}  // namespace

StatusOr<std::vector<FidelityMeasure>> ComputeFidelity(const CsvTable& sender,
                                                       const CsvTable& input,
                                                       const CsvTable* output,
                                                       const FidelityOptions& options) {
  std::vector<FidelityMeasure> out;
  MIMIC_ASSIGN_OR_RETURN(const ObserverColumns in, ReadObserver(input));

  // Sender side: the sender's rows, each with the observer's reading of the
  // same input frame.
  MIMIC_ASSIGN_OR_RETURN(const Series* s_frame, sender.Require("frame"));
  MIMIC_ASSIGN_OR_RETURN(const Series* jaw, sender.Require("jaw_open"));
  MIMIC_ASSIGN_OR_RETURN(auto zyg, RequireAll(sender, {"zygomatic_major_l", "zygomatic_major_r"}));
  MIMIC_ASSIGN_OR_RETURN(auto lids, RequireAll(sender, {"upper_eyelid_l", "upper_eyelid_r"}));
  MIMIC_ASSIGN_OR_RETURN(auto front, RequireAll(sender, {"frontalis_inner_l", "frontalis_inner_r",
                                                         "frontalis_outer_l", "frontalis_outer_r"}));
  MIMIC_ASSIGN_OR_RETURN(const Series* head_roll, sender.Require("head_roll"));
  MIMIC_ASSIGN_OR_RETURN(const Series* head_yaw, sender.Require("head_yaw"));
  const Series smile = Mean(zyg), lid = Mean(lids), brow = Mean(front);

  const std::vector<std::ptrdiff_t> input_row = JoinByFrame(*s_frame, *in.frame);
  const size_t n = sender.rows();
  Series o_open(n, kNaN), o_width(n, kNaN), o_closure(n, kNaN), o_ear(n, kNaN), o_brow(n, kNaN),
      o_roll(n, kNaN), o_yaw(n, kNaN);
  int64_t joined = 0;
  for (size_t i = 0; i < n; ++i) {
    if (input_row[i] < 0) continue;
    const auto r = static_cast<size_t>(input_row[i]);
    ++joined;
    o_open[i] = (*in.mouth_open)[r];
    o_width[i] = (*in.mouth_width)[r];
    o_ear[i] = in.ear[r];
    o_closure[i] = -in.ear[r];
    o_brow[i] = in.brow[r];
    o_roll[i] = (*in.roll)[r];
    o_yaw[i] = (*in.yaw)[r];
  }
  if (joined == 0) {
    return Corrupt("the sender's and the observer's logs share no frame index");
  }
  out.push_back(CorrelationMeasure("sender_jaw_corr", Pearson(*jaw, o_open), "jaw_open vs mouth_open"));
  out.push_back(CorrelationMeasure("sender_smile_corr", Pearson(smile, o_width),
                                   "mean zygomatic_major vs mouth_width"));
  out.push_back(CorrelationMeasure("sender_lid_corr", Pearson(lid, o_closure),
                                   "mean upper_eyelid vs -mean EAR"));
  out.push_back(CorrelationMeasure("sender_brow_corr", Pearson(brow, o_brow),
                                   "mean frontalis vs mean brow raise"));
  out.push_back(CorrelationMeasure("sender_roll_corr", Pearson(*head_roll, o_roll),
                                   "head_roll vs eye-line roll"));
  out.push_back(CorrelationMeasure("sender_yaw_corr", Pearson(*head_yaw, o_yaw),
                                   "head_yaw vs nose-offset yaw"));
  const EventMatch blinks =
      MatchEvents(Runs(ObserverBlinkFrames(o_ear, options.blink_ratio)),
                  Runs(FramesAbove(lid, options.lid_threshold)), options.blink_tolerance_frames);
  out.push_back(BlinkMeasure("blink_f1", blinks, "observed blinks", "by Mimic",
                             options.blink_tolerance_frames));

  if (output == nullptr) return out;
  MIMIC_ASSIGN_OR_RETURN(const ObserverColumns rendered, ReadObserver(*output));
  const double in_period = MedianInterval(*in.time);
  const double out_period = MedianInterval(*rendered.time);
  if (in_period <= 0 || out_period <= 0) {
    return Corrupt("the observer logs' time_s columns do not increase");
  }
  Series out_times = *rendered.time;
  for (double& t : out_times) t += options.output_start_s;
  auto resample = [&](const Series& v) {
    return SampleNearest(out_times, v, *in.time, out_period);
  };
  Series in_closure(in.ear.size());
  for (size_t i = 0; i < in.ear.size(); ++i) in_closure[i] = -in.ear[i];
  Series rendered_closure(rendered.ear.size());
  for (size_t i = 0; i < rendered.ear.size(); ++i) rendered_closure[i] = -rendered.ear[i];
  const Series r_open = resample(*rendered.mouth_open), r_width = resample(*rendered.mouth_width),
               r_closure = resample(rendered_closure), r_roll = resample(*rendered.roll);
  const int64_t max_lag = std::llround(options.max_lag_s / in_period);
  const std::vector<std::span<const double>> a = {*in.mouth_open, *in.mouth_width, in_closure,
                                                  *in.roll};
  const std::vector<std::span<const double>> b = {r_open, r_width, r_closure, r_roll};
  const int64_t lag = BestJointLag(a, b, max_lag);
  const std::string at = "at the chain's lag " + std::to_string(lag) + " frames";
  out.push_back(CorrelationMeasure("e2e_mouth_open_corr", PearsonAtLag(a[0], b[0], lag),
                                   "mouth_open in vs out " + at));
  out.push_back(CorrelationMeasure("e2e_mouth_width_corr", PearsonAtLag(a[1], b[1], lag),
                                   "mouth_width in vs out " + at));
  out.push_back(CorrelationMeasure("e2e_eye_closure_corr", PearsonAtLag(a[2], b[2], lag),
                                   "-mean EAR in vs out " + at));
  out.push_back(CorrelationMeasure("e2e_head_roll_corr", PearsonAtLag(a[3], b[3], lag),
                                   "roll in vs out " + at));
  // The far face's blinks as the judge sees them on the rendered video,
  // by the same rule as the person's, at the chain's lag (the output from
  // `lag` frames on lines up with the input from frame 0).
  const Series r_ear = resample(rendered.ear);
  const std::span<const double> r_ear_at_lag =
      std::span<const double>(r_ear).subspan(std::min(static_cast<size_t>(lag), r_ear.size()));
  const EventMatch far_blinks = MatchEvents(
      Runs(ObserverBlinkFrames(in.ear, options.blink_ratio)),
      Runs(ObserverBlinkFrames(r_ear_at_lag, options.blink_ratio)), options.blink_tolerance_frames);
  out.push_back(BlinkMeasure("e2e_blink_f1", far_blinks, "blinks in", "on the far face",
                             options.blink_tolerance_frames, " " + at));
  char note[160];
  std::snprintf(note, sizeof note, "best joint lag in 0..%.2f s (%lld input frames)",
                options.max_lag_s, static_cast<long long>(max_lag));
  out.push_back({"e2e_lag_s", lag * in_period, "s", note});
  return out;
}

StatusOr<std::vector<FidelityMeasure>> ObserverAgreement(const CsvTable& judge,
                                                         const CsvTable& second,
                                                         const FidelityOptions& options) {
  MIMIC_ASSIGN_OR_RETURN(const ObserverColumns a, ReadObserver(judge));
  MIMIC_ASSIGN_OR_RETURN(const ObserverColumns b, ReadObserver(second));
  // The second reading on the judge's rows (NaN where it has no frame).
  const std::vector<std::ptrdiff_t> second_row = JoinByFrame(*a.frame, *b.frame);
  const size_t n = a.frame->size();
  Series open(n, kNaN), width(n, kNaN), ear(n, kNaN), brow(n, kNaN);
  int64_t joined = 0;
  for (size_t i = 0; i < n; ++i) {
    if (second_row[i] < 0) continue;
    const auto r = static_cast<size_t>(second_row[i]);
    ++joined;
    open[i] = (*b.mouth_open)[r];
    width[i] = (*b.mouth_width)[r];
    ear[i] = b.ear[r];
    brow[i] = b.brow[r];
  }
  if (joined == 0) return Corrupt("the two observers' logs share no frame index");
  std::vector<FidelityMeasure> out;
  out.push_back(CorrelationMeasure("observers_mouth_open_corr", Pearson(open, *a.mouth_open),
                                   "second observer vs the judge, mouth_open"));
  out.push_back(CorrelationMeasure("observers_mouth_width_corr", Pearson(width, *a.mouth_width),
                                   "second observer vs the judge, mouth_width"));
  out.push_back(CorrelationMeasure("observers_eye_closure_corr", Pearson(ear, a.ear),
                                   "second observer vs the judge, mean EAR"));
  out.push_back(CorrelationMeasure("observers_brow_corr", Pearson(brow, a.brow),
                                   "second observer vs the judge, mean brow raise"));
  const EventMatch blinks = MatchEvents(Runs(ObserverBlinkFrames(a.ear, options.blink_ratio)),
                                        Runs(ObserverBlinkFrames(ear, options.blink_ratio)),
                                        options.blink_tolerance_frames);
  out.push_back(BlinkMeasure("observers_blink_f1", blinks, "blinks by the judge",
                             "by the second observer", options.blink_tolerance_frames));
  return out;
}

Status WriteFidelityJson(const std::string& path, const std::string& prefix,
                         const std::vector<FidelityMeasure>& measures) {
  nlohmann::json rows = nlohmann::json::array();
  for (const FidelityMeasure& m : measures) {
    rows.push_back({{"name", prefix.empty() ? m.name : prefix + "." + m.name},
                    {"value", std::round(m.value * 1e4) / 1e4},
                    {"unit", m.unit},
                    {"note", m.note}});
  }
  return WriteFileAtomic(path, rows.dump(1) + "\n");
}

StatusOr<std::vector<FidelityTrace>> FidelityTraces(const CsvTable& sender,
                                                    const CsvTable& input) {
  struct Pair {
    const char* title;
    std::vector<std::string> mimic;     // averaged
    std::vector<std::string> observer;  // averaged
    double observer_sign;
  };
  const std::vector<Pair> pairs = {
      {"jaw_open vs mouth opening", {"jaw_open"}, {"mouth_open"}, 1},
      {"mean zygomatic major vs mouth width", {"zygomatic_major_l", "zygomatic_major_r"},
       {"mouth_width"}, 1},
      {"mean upper lid vs eye closure (-EAR)", {"upper_eyelid_l", "upper_eyelid_r"},
       {"ear_l", "ear_r"}, -1},
      {"mean frontalis vs brow raise",
       {"frontalis_inner_l", "frontalis_inner_r", "frontalis_outer_l", "frontalis_outer_r"},
       {"brow_l", "brow_r"}, 1},
      {"head_roll vs eye-line roll", {"head_roll"}, {"roll"}, 1},
      {"head_yaw vs nose-offset yaw", {"head_yaw"}, {"yaw"}, 1},
  };
  MIMIC_ASSIGN_OR_RETURN(const std::vector<double>* sender_frame, sender.Require("frame"));
  MIMIC_ASSIGN_OR_RETURN(const std::vector<double>* input_frame, input.Require("frame"));
  MIMIC_ASSIGN_OR_RETURN(const std::vector<double>* input_time, input.Require("time_s"));
  MIMIC_ASSIGN_OR_RETURN(const std::vector<double>* found, input.Require("found"));
  // The sender's row for each input row.
  const std::vector<std::ptrdiff_t> sender_row = JoinByFrame(*input_frame, *sender_frame);
  std::vector<FidelityTrace> traces;
  for (const Pair& p : pairs) {
    std::vector<const std::vector<double>*> m, o;
    for (const auto& c : p.mimic) {
      MIMIC_ASSIGN_OR_RETURN(const std::vector<double>* col, sender.Require(c));
      m.push_back(col);
    }
    for (const auto& c : p.observer) {
      MIMIC_ASSIGN_OR_RETURN(const std::vector<double>* col, input.Require(c));
      o.push_back(col);
    }
    FidelityTrace t;
    t.name = p.title;
    for (size_t i = 0; i < input_frame->size(); ++i) {
      const std::ptrdiff_t row = sender_row[i];
      t.time_s.push_back((*input_time)[i]);
      double mv = NAN, ov = NAN;
      if (row >= 0) {
        mv = 0;
        for (const auto* col : m) mv += (*col)[static_cast<size_t>(row)] / m.size();
      }
      if ((*found)[i] > 0) {
        ov = 0;
        for (const auto* col : o) ov += p.observer_sign * (*col)[i] / o.size();
      }
      t.mimic.push_back(mv);
      t.observer.push_back(ov);
    }
    traces.push_back(std::move(t));
  }
  return traces;
}

}  // namespace mimic
