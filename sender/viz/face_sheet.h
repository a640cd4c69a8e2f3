// Still pictures of the physically based face (common/face) through the
// renderer (common/render), for mimic-face: a face from a preset name and
// an activation spec, one PNG of it, and a labelled contact sheet of the
// presets and of every control alone at full strength. The contact sheet's
// labels are drawn with OpenCV's Hershey font; the render library links no
// OpenCV.
//
// Units: sizes in pixels; zoom relative to the default camera (head and
// neck).
// Thread-safety: call on one thread (each call makes its own GL context).
#pragma once

#include "common/appearance/appearance.h"

#include <string>
#include <utility>

#include "common/base/status.h"
#include "common/motor/motor_set.h"
#include "common/render/face_renderer.h"

namespace mimic {

// "WxH" with 16 <= W, H <= 8192; kInvalidArgument naming --size otherwise.
StatusOr<std::pair<int, int>> ParseSize(const std::string& text);

// The preset `expression` (neutral when empty) with `activations` applied
// on top: "name=value,..." sets named controls, 30 plain numbers the whole
// vector in table order. kInvalidArgument naming the flag (--expression,
// --activations) and the bad name or value.
StatusOr<MotorVector> FaceFromSpec(const std::string& expression, const std::string& activations);

// The generic head's shape from "name=value,..." (kConformationParamFields,
// e.g. "eye_size=1.2,brow_height=0.8"; the others at 1): kInvalidArgument
// naming --shape and the bad name, or a value outside [0.8, 1.2].
StatusOr<Conformation> ConformationFromSpec(const std::string& spec);

// The renderer's camera moved `zoom` times closer to the face.
CameraOptions Zoomed(double zoom);

// The face settled at `y`, rendered at w x h, written as a PNG; the
// generic head, or one of another shape.
Status WriteFacePng(const std::string& path, const MotorVector& y, int w, int h, double zoom,
                    const Conformation& conformation = {});
// The same for the person of `appearance` (common/appearance/appearance.h):
// the head built with its shape, wearing its picture.
Status WriteFacePng(const std::string& path, const MotorVector& y, int w, int h, double zoom,
                    const Appearance& appearance);

// The contact sheet, cells of cell_w x cell_h.
Status WriteContactSheet(const std::string& path, int cell_w, int cell_h);

}  // namespace mimic
