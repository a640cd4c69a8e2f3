// DrawAnnotations: the sender's picture of what it sees — the input frame
// with every region's tracked window (rotated and scaled with the unit that
// won), the best view and its score per region, a bar per view score (the
// region's X), and the mapped activations of a few headline controls.
// Used for the demo's side-by-side video and the call's own preview.
//
// Thread-safety: reentrant.
#pragma once

#include <opencv2/core.hpp>

#include "common/motor/motor_set.h"
#include "sender/track/perceptual_state.h"
#include "sender/track/tracker.h"

namespace mimic {

// `grey` is the analysed frame (CV_8UC1); returns a BGR image of the same size.
cv::Mat DrawAnnotations(const cv::Mat& grey, const PerceptualState& state, const Tracker& tracker,
                        const MotorVector& y);

}  // namespace mimic
