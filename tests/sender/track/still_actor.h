// Test helper: a synthetic actor made from Grace Hopper's portrait (Debian
// `facedetect`), 320x240, the face window 111 px wide at scale 1, centred
// in the frame unless the script moves it.
#pragma once

#include <cmath>
#include <functional>
#include <memory>

#include <cstdio>

#include "sender/capture/still_actor_source.h"

namespace mimic::testing {

inline constexpr char kStillPath[] = "/usr/share/doc/facedetect/examples/grace_hopper_512x512.jpg";
inline constexpr float kFaceWidth = 111.0f;
inline constexpr float kCentreX = 159.0f;
inline constexpr float kCentreY = 119.0f;

inline ActorState Neutral() {
  ActorState s;
  s.pose.tx = kCentreX;
  s.pose.ty = kCentreY;
  return s;
}

inline std::unique_ptr<StillActorSource> MakeActor(std::function<ActorState(int64_t)> script,
                                                   int64_t frames, uint64_t seed = 1) {
  StillActorOptions o;
  o.image_path = kStillPath;
  o.face_width_px = kFaceWidth;
  o.frame_count = frames;
  o.seed = seed;
  o.script = std::move(script);
  auto actor = StillActorSource::Open(o);
  if (!actor.ok()) {
    std::fprintf(stderr, "still actor: %s\n", actor.status().ToString().c_str());
    return nullptr;
  }
  return std::move(actor).value();
}

// The face window of a state with scale 1 and roll 0, as a manual ROI.
inline cv::Rect RoiOf(const ActorState& s) {
  const int w = static_cast<int>(kFaceWidth);
  return cv::Rect(static_cast<int>(std::lround(s.pose.tx - 0.5f * (w - 1))),
                  static_cast<int>(std::lround(s.pose.ty - 0.5f * (w - 1))), w, w);
}

}  // namespace mimic::testing
