#include "sender/calib/targets.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <utility>

namespace mimic {
namespace {

struct Builtin {
  const char* name;
  std::vector<std::pair<int, float>> controls;
};

const std::vector<Builtin>& Table() {
  static const std::vector<Builtin> kTable = {
      {"neutral", {}},
      {"smile", {{kZygomaticMajorL, 1}, {kZygomaticMajorR, 1}, {kOrbicularisOculiL, 0.3f},
                 {kOrbicularisOculiR, 0.3f}}},
      {"surprise", {{kFrontalisInnerL, 1}, {kFrontalisInnerR, 1}, {kFrontalisOuterL, 1},
                    {kFrontalisOuterR, 1}, {kJawOpen, 0.4f}}},
      {"frown", {{kCorrugatorL, 1}, {kCorrugatorR, 1}, {kDepressorAnguliOrisL, 1},
                 {kDepressorAnguliOrisR, 1}}},
      {"jaw_open", {{kJawOpen, 1}}},
      {"blink", {{kUpperEyelidL, 1}, {kUpperEyelidR, 1}}},
      {"blink_l", {{kUpperEyelidL, 1}}},
      {"blink_r", {{kUpperEyelidR, 1}}},
      {"pucker", {{kOrbicularisOris, 1}}},
  };
  return kTable;
}

}  // namespace

std::vector<std::string> BuiltinTargetNames() {
  std::vector<std::string> out;
  for (const auto& b : Table()) out.push_back(b.name);
  return out;
}

StatusOr<CalibrationTarget> BuiltinTarget(const std::string& name) {
  for (const auto& b : Table()) {
    if (name != b.name) continue;
    CalibrationTarget t{name, NeutralMotorVector()};
    for (const auto& [c, v] : b.controls) t.y[c] = v;
    return t;
  }
  std::string known;
  for (const auto& n : BuiltinTargetNames()) known += (known.empty() ? "" : ", ") + n;
  return NotFound("unknown expression '" + name + "' (built in: " + known +
                  "; or define it with --expression NAME=control:value,...)");
}

StatusOr<CalibrationTarget> ParseTarget(const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0) {
    return InvalidArgument("bad expression '" + spec + "' (expected NAME=control:value,...)");
  }
  CalibrationTarget t{spec.substr(0, eq), NeutralMotorVector()};
  std::string rest = spec.substr(eq + 1);
  size_t pos = 0;
  while (pos <= rest.size() && !rest.empty()) {
    const size_t comma = rest.find(',', pos);
    const std::string item = rest.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    const auto colon = item.find(':');
    if (colon == std::string::npos) {
      return InvalidArgument("bad expression '" + spec + "': '" + item + "' is not control:value");
    }
    const auto c = FindControl(item.substr(0, colon));
    if (!c || *c >= kNumMuscles) {
      return InvalidArgument("bad expression '" + spec + "': no face control '" +
                             item.substr(0, colon) + "'");
    }
    char* end = nullptr;
    const std::string num = item.substr(colon + 1);
    const double v = std::strtod(num.c_str(), &end);
    if (num.empty() || *end != '\0' || !std::isfinite(v) || v < Info(*c).min || v > Info(*c).max) {
      return InvalidArgument("bad expression '" + spec + "': value '" + num + "' of " +
                             item.substr(0, colon) + " is not in its range");
    }
    t.y[*c] = static_cast<float>(v);
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return t;
}

int ResolvedSegments::TargetAt(double t_s) const {
  const int s = SegmentAt(segments, t_s);
  return s < 0 ? -1 : target_of[s];
}

StatusOr<ResolvedSegments> ResolveSegments(const std::vector<std::string>& texts,
                                           const std::vector<CalibrationTarget>& defined) {
  ResolvedSegments r;
  if (texts.empty()) return r;
  for (const auto& text : texts) {
    MIMIC_ASSIGN_OR_RETURN(LabelledSegment seg, ParseSegment(text));
    r.segments.push_back(seg);
  }
  MIMIC_ASSIGN_OR_RETURN(r.segments, CheckSegments(std::move(r.segments)));
  for (const auto& seg : r.segments) {
    int idx = -1;
    for (size_t k = 0; k < r.targets.size(); ++k) {
      if (r.targets[k].name == seg.label) idx = static_cast<int>(k);
    }
    if (idx < 0) {
      const auto known = std::find_if(defined.begin(), defined.end(),
                                      [&](const CalibrationTarget& t) { return t.name == seg.label; });
      if (known != defined.end()) {
        r.targets.push_back(*known);
      } else {
        MIMIC_ASSIGN_OR_RETURN(CalibrationTarget t, BuiltinTarget(seg.label));
        r.targets.push_back(t);
      }
      idx = static_cast<int>(r.targets.size()) - 1;
    }
    r.target_of.push_back(idx);
  }
  return r;
}

}  // namespace mimic
