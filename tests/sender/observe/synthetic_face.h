// A 68-point face drawn by hand (dlib / iBUG 300-W indices, landmarks.h):
// upright, frontal, IOD (outer eye corners) 100 px, centred near
// (200, 200), plus the edits the observation tests make to it. Only the
// geometry the observer reads is meaningful; the jaw line is a plausible arc.
#pragma once

#include <cmath>

#include "sender/observe/landmarks.h"

namespace mimic::testing_face {

inline Landmarks NeutralFace() {
  Landmarks l;
  auto set = [&](int i, float x, float y) { l.p[i] = Eigen::Vector2f(x, y); };
  for (int i = 0; i <= 16; ++i) {
    const float a = static_cast<float>(M_PI) * i / 16;  // right ear → chin → left ear
    set(i, 200 - 75 * std::cos(a), 180 + 120 * std::sin(a));
  }
  for (int i = 0; i < 5; ++i) {
    const float bump = (i == 2) ? -3 : (i == 1 || i == 3) ? -2 : 0;
    set(17 + i, 140 + 12.5f * i, 140 + bump);  // subject's right brow
    set(22 + i, 210 + 12.5f * i, 140 + bump);  // left brow
  }
  set(27, 200, 160);
  set(28, 200, 175);
  set(29, 200, 190);
  set(30, 200, 205);  // nose tip: 35 px = 0.35 IOD below the eye line
  for (int i = 0; i < 5; ++i) set(31 + i, 185 + 7.5f * i, 215);
  // Subject's right eye (image left), then left eye: EAR = 20 / 60.
  set(36, 150, 170), set(37, 158, 165), set(38, 172, 165), set(39, 180, 170);
  set(40, 172, 175), set(41, 158, 175);
  set(42, 220, 170), set(43, 228, 165), set(44, 242, 165), set(45, 250, 170);
  set(46, 242, 175), set(47, 228, 175);
  // Outer lip: corners 48, 54 (60 px apart), top 49–53, bottom 55–59.
  set(48, 170, 250), set(49, 180, 244), set(50, 190, 242), set(51, 200, 243);
  set(52, 210, 242), set(53, 220, 244), set(54, 230, 250), set(55, 220, 257);
  set(56, 210, 259), set(57, 200, 260), set(58, 190, 259), set(59, 180, 257);
  // Inner lip: corners 60, 64 (44 px apart), top 61–63, bottom 65–67.
  set(60, 178, 250), set(61, 188, 249), set(62, 200, 249), set(63, 212, 249);
  set(64, 222, 250), set(65, 212, 251), set(66, 200, 251), set(67, 188, 251);
  l.box_x = 125, l.box_y = 120, l.box_w = 150, l.box_h = 180;
  return l;
}

// Drops the lower lip and jaw by `px`.
inline Landmarks OpenMouth(Landmarks l, float px) {
  for (int i : {55, 56, 57, 58, 59, 65, 66, 67}) l.p[i].y() += px;
  for (int i = 4; i <= 12; ++i) l.p[i].y() += px;
  return l;
}

// Moves the mouth corners outward by `px` each (a smile's widening).
inline Landmarks WidenMouth(Landmarks l, float px) {
  l.p[48].x() -= px, l.p[60].x() -= px;
  l.p[54].x() += px, l.p[64].x() += px;
  return l;
}

// Lowers one eye's upper lid by `fraction` of the lid gap (1 = shut).
// `first` is 36 (subject's right eye) or 42 (left).
inline Landmarks CloseEye(Landmarks l, int first, float fraction) {
  for (auto [top, bottom] : {std::pair{first + 1, first + 5}, std::pair{first + 2, first + 4}}) {
    l.p[top].y() += fraction * (l.p[bottom].y() - l.p[top].y());
  }
  return l;
}

// Raises one brow (first = 17 right, 22 left) by `px`.
inline Landmarks RaiseBrow(Landmarks l, int first, float px) {
  for (int i = first; i < first + 5; ++i) l.p[i].y() -= px;
  return l;
}

// Moves the nose (27–35) by (dx, dy): what a head turn or nod does to it
// relative to the eyes.
inline Landmarks ShiftNose(Landmarks l, float dx, float dy) {
  for (int i = 27; i <= 35; ++i) l.p[i] += Eigen::Vector2f(dx, dy);
  return l;
}

// Rotates the whole face by `radians` about (cx, cy), clockwise on screen
// for radians > 0 (image y points down), then scales it by `scale`.
inline Landmarks Transform(Landmarks l, float radians, float scale = 1.0f, float cx = 200,
                           float cy = 200) {
  const float c = std::cos(radians), s = std::sin(radians);
  for (auto& q : l.p) {
    const Eigen::Vector2f d = q - Eigen::Vector2f(cx, cy);
    q = Eigen::Vector2f(cx, cy) + scale * Eigen::Vector2f(c * d.x() - s * d.y(),
                                                          s * d.x() + c * d.y());
  }
  return l;
}

}  // namespace mimic::testing_face
