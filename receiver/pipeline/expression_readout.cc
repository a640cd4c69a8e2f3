#include "receiver/pipeline/expression_readout.h"

#include <cstdio>
#include <limits>

namespace mimic {

ExpressionReadout::ExpressionReadout() : ExpressionReadout(Expressions()) {}

ExpressionReadout::ExpressionReadout(std::vector<Expression> expressions)
    : expressions_(std::move(expressions)) {}

ExpressionReading ExpressionReadout::Read(const MotorVector& y) const {
  ExpressionReading best;
  float d1 = std::numeric_limits<float>::infinity(), d2 = d1;
  for (const auto& e : expressions_) {
    const float d = (y.head<kNumMuscles>() - e.y.head<kNumMuscles>()).norm();
    if (d < d1) {
      d2 = d1;
      d1 = d;
      best.name = std::string(e.name);
    } else if (d < d2) {
      d2 = d;
    }
  }
  best.distance = d1;
  if (expressions_.size() < 2 || !(d2 > 0)) {
    best.confidence = expressions_.empty() ? 0.0f : 1.0f;
  } else {
    best.confidence = 1.0f - d1 / d2;
  }
  return best;
}

std::string ExpressionReadout::JsonLine(const MotorVector& y, const char* state,
                                        double t_ms) const {
  const ExpressionReading r = Read(y);
  char line[256];
  std::snprintf(line, sizeof(line),
                "{\"t_ms\": %.1f, \"expression\": \"%s\", \"confidence\": %.3f, \"state\": \"%s\"}",
                t_ms, r.name.c_str(), r.confidence, state);
  return line;
}

void ExpressionReadout::Print(const RenderedFrame& f, Micros since_start_us) const {
  std::printf("%s\n", JsonLine(f.motor, PlayoutStateName(f.state), since_start_us / 1e3).c_str());
  std::fflush(stdout);
}

}  // namespace mimic
