// Where the landmark observer (dlib's 68 points, sender/observe/
// landmark_detector.h) reads the rendered rest head's landmarks, against
// the model's own table of them (sender/calib/model_landmarks.h). The
// shape fit (shape_fit.h) compares a person's landmarks, read by the same
// observer, with the head's, so it must use the head's as the observer
// reads them: the table's points were traced on a render that cut the chin
// off, and its jaw line lies on the silhouette, so dlib reads the rendered
// chin about 22 mm below the table's and the jaw line 5–20 mm lower and
// wider (docs/appearance.md, "Fitting the shape").
//
//   offset_k(c) = base_k + Σ_j slope_jk (c_j − 1)
//
// for landmark k and conformation c (parameters in kConformationParams
// order), in the head frame's x and y; the table's depth is kept. Measured
// on renders of the head at rest, 640×480 at zoom 1.5 with head_ty −0.1
// (the whole face in the picture), each reading the mean over a 3 × 3 grid
// of sub-pixel shifts of the head, traced back to the table point's depth:
// base at the default conformation, slope_j the central difference between
// c_j = 0.8 and 1.2 with the others at 1, for the eye points (36–47) and
// the eyes' spacing and size between 0.9 and 1.1: the observer follows the
// rendered eye only so far (at a spacing of 1.2 it read the outer corners
// closer together than at 1.0; docs/appearance.md, "Fitting the shape").
// `MIMIC_PRINT_OBSERVER_OFFSETS=1 build/tests/shape_fit_observer_test`
// (under a display) measures and prints the table; the same test fails
// when a re-rendered head and the table disagree, e.g. after a change to
// the mesh or to the renderer.
//
// Units: mm. Thread-safety: immutable data.
#pragma once

#include "common/face/face_model.h"
#include "sender/calib/model_landmarks.h"

namespace mimic {

struct ObserverOffsets {
  float base[kNumModelLandmarks][2];
  float slope[kNumConformationParams][kNumModelLandmarks][2];
};

const ObserverOffsets& ModelObserverOffsets();

}  // namespace mimic
