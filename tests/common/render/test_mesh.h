// A procedural stand-in head for renderer tests that must not depend on the
// face model: an ellipsoid skull of skin, two eyeballs (sclera with an iris
// and pupil facing +z), and a lip ellipsoid with a dark mouth slot in front.
// Known points (pupil centres, mouth centre, a cheek point) let tests
// project where each material must appear.
//
// Units: millimetres, head frame of face_mesh.h. Thread-safety: values.
#pragma once

#include <Eigen/Core>

#include "common/face/face_mesh.h"

namespace mimic::testing {

struct TestHead {
  FaceMesh mesh;
  Eigen::Vector3f left_pupil;   // front-most point of the subject's left eye
  Eigen::Vector3f right_pupil;
  Eigen::Vector3f left_sclera;  // a point on the white, beside the iris
  Eigen::Vector3f mouth_centre; // front of the dark mouth slot
  Eigen::Vector3f upper_lip;    // front of the lip above the slot
  Eigen::Vector3f cheek;        // a skin point on the subject's left cheek
  Eigen::Vector3f forehead;
  // Vertex range [begin, end) of the lip ellipsoid, for deforming it.
  size_t lips_begin = 0, lips_end = 0;
};

// `with_eyes` false leaves out the eyeballs (a different topology).
TestHead MakeTestHead(bool with_eyes = true);

}  // namespace mimic::testing
