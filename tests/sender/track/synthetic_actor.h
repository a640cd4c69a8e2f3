// Test helper: the synthetic actor (rendered face model), 320x240, settled
// expressions, and the manual ROI that puts the face window's centre on the
// true face centre.
#pragma once

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>

#include <opencv2/core.hpp>

#include "common/face/expressions.h"
#include "sender/capture/synthetic_actor_source.h"

namespace mimic::testing {

inline constexpr int kActorFaceWindow = 121;  // pixels at scale 1

inline ActorFrame Expression(const char* name) {
  ActorFrame f;
  f.y = *FindExpression(name);
  return f;
}

inline std::unique_ptr<SyntheticActorSource> MakeSyntheticActor(
    std::function<ActorFrame(int64_t)> script, int64_t frames, uint64_t seed = 1) {
  SyntheticActorOptions o;
  o.frame_count = frames;
  o.settle = true;
  o.seed = seed;
  o.script = std::move(script);
  auto actor = SyntheticActorSource::Open(o);
  if (!actor.ok()) {
    std::fprintf(stderr, "synthetic actor: %s\n", actor.status().ToString().c_str());
    return nullptr;
  }
  return std::move(actor).value();
}

// The face window around the true face centre of `frame` (scale 1, roll 0).
inline cv::Rect RoiAround(float tx, float ty) {
  const int half = (kActorFaceWindow - 1) / 2;
  return cv::Rect(static_cast<int>(std::lround(tx)) - half,
                  static_cast<int>(std::lround(ty)) - half, kActorFaceWindow, kActorFaceWindow);
}

}  // namespace mimic::testing
