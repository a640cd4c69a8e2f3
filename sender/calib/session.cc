#include "sender/calib/session.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>

namespace mimic {
namespace {

bool ParseNumber(const std::string& s, double* v) {
  if (s.empty()) return false;
  for (char c : s) {
    if (!std::isdigit(static_cast<unsigned char>(c)) && c != '.') return false;
  }
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end && *end == '\0' && std::isfinite(*v);
}

}  // namespace

StatusOr<LabelledSegment> ParseSegment(const std::string& text) {
  const auto bad = [&](const std::string& why) {
    return InvalidArgument("bad segment '" + text + "': " + why +
                           " (expected START-END[s|ms]=LABEL, e.g. 0-2s=neutral)");
  };
  const auto eq = text.find('=');
  if (eq == std::string::npos) return bad("no '='");
  std::string range = text.substr(0, eq);
  LabelledSegment seg;
  seg.label = text.substr(eq + 1);
  if (seg.label.empty()) return bad("empty label");
  for (char c : seg.label) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') {
      return bad("label may only hold letters, digits, '_' and '-'");
    }
  }
  double unit = 1;
  if (range.size() > 2 && range.compare(range.size() - 2, 2, "ms") == 0) {
    unit = 1e-3;
    range.resize(range.size() - 2);
  } else if (!range.empty() && range.back() == 's') {
    range.pop_back();
  }
  const auto dash = range.find('-');
  if (dash == std::string::npos) return bad("no '-' between start and end");
  double a = 0, b = 0;
  if (!ParseNumber(range.substr(0, dash), &a) || !ParseNumber(range.substr(dash + 1), &b)) {
    return bad("start and end must be non-negative numbers");
  }
  if (!(a < b)) return bad("start must be before end");
  seg.start_s = a * unit;
  seg.end_s = b * unit;
  return seg;
}

StatusOr<std::vector<LabelledSegment>> CheckSegments(std::vector<LabelledSegment> segments) {
  if (segments.empty()) return InvalidArgument("no segments given");
  std::sort(segments.begin(), segments.end(),
            [](const auto& a, const auto& b) { return a.start_s < b.start_s; });
  for (size_t i = 1; i < segments.size(); ++i) {
    if (segments[i].start_s < segments[i - 1].end_s) {
      return InvalidArgument("segments '" + segments[i - 1].label + "' and '" + segments[i].label +
                             "' overlap");
    }
  }
  return segments;
}

int SegmentAt(const std::vector<LabelledSegment>& segments, double t_s) {
  for (size_t i = 0; i < segments.size(); ++i) {
    if (t_s >= segments[i].start_s && t_s < segments[i].end_s) return static_cast<int>(i);
  }
  return -1;
}

StatusOr<ModelDrivenSession> ModelDrivenSession::Create(std::vector<CalibrationTarget> targets,
                                                        const SessionOptions& options) {
  if (targets.empty()) return InvalidArgument("calibration session: no targets");
  if (!(options.countdown_s >= 0) || !(options.hold_s > 0) || !(options.settle_s >= 0) ||
      !(options.settle_s < options.hold_s) || !std::isfinite(options.countdown_s + options.hold_s)) {
    return InvalidArgument(
        "calibration session: need countdown >= 0, hold > 0 and 0 <= settle < hold");
  }
  ModelDrivenSession s;
  s.targets_ = std::move(targets);
  s.options_ = options;
  return s;
}

double ModelDrivenSession::duration_s() const {
  return static_cast<double>(targets_.size()) * (options_.countdown_s + options_.hold_s);
}

ModelDrivenSession::Step ModelDrivenSession::At(double t_s) const {
  Step step;
  const double period = options_.countdown_s + options_.hold_s;
  const double total = duration_s();
  if (!(t_s < total)) return step;  // done (also NaN)
  const double t = std::max(t_s, 0.0);
  const int k = std::min(static_cast<int>(t / period), static_cast<int>(targets_.size()) - 1);
  const double in = t - k * period;
  step.target = k;
  if (in < options_.countdown_s) {
    step.phase = Phase::kCountdown;
    step.remaining_s = options_.countdown_s - in;
  } else {
    step.phase = Phase::kHold;
    step.remaining_s = period - in;
  }
  step.progress = t / total;
  return step;
}

int ModelDrivenSession::LabelFor(double t_s) const {
  const Step s = At(t_s);
  if (s.phase != Phase::kHold || t_s < 0) return -1;
  return s.remaining_s <= options_.hold_s - options_.settle_s ? s.target : -1;
}

std::vector<LabelledSegment> ModelDrivenSession::Segments() const {
  std::vector<LabelledSegment> out;
  const double period = options_.countdown_s + options_.hold_s;
  for (size_t k = 0; k < targets_.size(); ++k) {
    const double start = k * period + options_.countdown_s + options_.settle_s;
    out.push_back({start, (k + 1) * period, targets_[k].name});
  }
  return out;
}

}  // namespace mimic
