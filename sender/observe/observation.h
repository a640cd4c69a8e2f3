// Observation: the observer's per-frame readings of a face, computed from
// its 68 landmarks (landmarks.h for the indices), and nothing else. These
// are the signals Mimic's activations are judged against (issue 13).
//
// With pᵢ the landmarks, IOD = |p36 − p45| (outer eye corners), and the eye
// line from p36 (image left) to p45 (image right), unit vector u,
// midpoint m, and n = u rotated +90° (image down when the head is upright):
//
//   mouth_open   = |p62 − p66| / |p60 − p64|     (inner lips over inner width)
//   mouth_width  = |p48 − p54| / IOD             (outer mouth corners)
//   ear_r        = (|p37 − p41| + |p38 − p40|) / (2 |p36 − p39|)
//   ear_l        = (|p43 − p47| + |p44 − p46|) / (2 |p42 − p45|)
//                  (eye aspect ratio, Soukupová & Čech 2016; ~0.3 open,
//                   → 0 closed)
//   brow_r, brow_l = (eye-line y − mean brow y) / IOD in the eye-line frame
//                  (points rotated by −roll about m, so a tilted head reads
//                   the same as an upright one): −mean((pᵢ − m)·n) / IOD
//                   over the brow's points, 17–21 (subject's right) and
//                   22–26 (left); > 0 above the eye line, grows when raised
//   roll         = atan2(u.y, u.x), radians; +ve = clockwise in the image
//                  (y down), the sense of the motor vector's head_roll
//   yaw          = (p30 − m)·u / IOD: the nose tip's offset along the eye
//                  line; +ve = nose toward the image's right = the subject
//                  turned toward their own left in an unmirrored camera,
//                  the sense of the motor vector's head_yaw
//   pitch        = (p30 − m)·n / IOD: a proxy, ~0.5–0.7 facing the camera,
//                  grows when the chin goes down (head_pitch +ve)
//
// "Left"/"right" are the subject's own sides (motor_set.h). A ratio whose
// denominator is under 1e-3 px (degenerate points) is NaN: not measured.
//
// Units: the ratios are unitless; roll is radians; iod is pixels.
//
// Thread-safety: pure functions of their arguments.
#pragma once

#include "sender/observe/landmarks.h"

namespace mimic {

struct ObserverSignals {
  float mouth_open = 0;
  float mouth_width = 0;
  float ear_l = 0;
  float ear_r = 0;
  float brow_l = 0;
  float brow_r = 0;
  float roll = 0;
  float yaw = 0;
  float pitch = 0;
  float iod = 0;  // pixels
};

ObserverSignals Measure(const Landmarks& landmarks);

}  // namespace mimic
