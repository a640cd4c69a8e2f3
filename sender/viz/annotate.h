// DrawAnnotations: the sender's picture of what it sees — the input frame
// with every region's tracked window (rotated and scaled with the unit that
// won), the best view and its score per region, a bar per view score (the
// region's X), and the mapped activations of a few headline controls.
// Used for the demo's side-by-side video and the call's own preview; the
// plainer frame and the X(t) charts below for mimic-track.
//
// Thread-safety: reentrant.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "common/motor/motor_set.h"
#include "sender/track/perceptual_state.h"
#include "sender/track/tracker.h"

namespace mimic {

// `grey` is the analysed frame (CV_8UC1); returns a BGR image of the same size.
cv::Mat DrawAnnotations(const cv::Mat& grey, const PerceptualState& state, const Tracker& tracker,
                        const MotorVector& y);

// Every region's tracked window drawn on `bgr` (CV_8UC3) when the face is
// found, each in its palette colour (line_chart.h).
void DrawTrackedRegions(const PerceptualState& state, const Tracker& tracker, cv::Mat* bgr);

// mimic-track's frame: the windows and "face|lost CONFIDENCE" in a corner.
cv::Mat DrawTrackedFrame(const cv::Mat& grey, const PerceptualState& state, const Tracker& tracker);

// X(t) of every region over `states` (one chart a region, one line a
// view; no score where a view did not exist yet or the face was not
// found), stacked; `title` follows "X(t) REGION - ".
cv::Mat DrawScoreCharts(const std::vector<PerceptualState>& states, const Tracker& tracker,
                        const std::string& title);

}  // namespace mimic
