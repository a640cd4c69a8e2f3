// The paper's Figure 2 for a run of the sender: (a) input frames, (b) view
// scores X(t) per region, (c) muscle activations Y(t), (d) the face model
// rendered with the activations of the same frames — from the per-frame
// CSV that `mimic-send --csv` writes (frame_csv.h) and the input video.
// The panels are the frames where the face moves most (the largest
// activation, spread over the clip); the rendered faces look straight on
// (pose is in the charts).
//
// Units: thumb is the height of a frame in pixels.
// Thread-safety: call on one thread (it makes a GL context).
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "common/base/status.h"
#include "sender/pipeline/frame_csv.h"

namespace mimic {

struct Figure2 {
  cv::Mat image;                    // BGR
  std::vector<double> panel_times;  // seconds
};

// kNotFound for a video that does not open; kCorrupt when it has fewer
// frames than the CSV.
StatusOr<Figure2> DrawFigure2(const std::vector<FrameCsvRow>& rows, const std::string& video,
                              int panels, int thumb);

}  // namespace mimic
