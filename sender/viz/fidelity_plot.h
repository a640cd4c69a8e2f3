// FidelityPlot: the paper's Figure 2 turned on Mimic's own output — for one
// clip, each streamed activation against the independent observer's signal
// it should follow (jaw_open vs mouth opening, mean zygomatic vs mouth
// width, mean upper lid vs eye closure −EAR, mean frontalis vs brow raise,
// head roll and yaw vs the eye line's), over time, one panel each.
//
// Both traces of a panel are standardised over the clip (zero mean, unit
// spread), since a correlation is what judges them: the picture shows
// where they move together and where not.
//
// Thread-safety: a pure function.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "common/base/status.h"

namespace mimic {

struct FidelityTrace {
  std::string name;            // e.g. "jaw_open vs mouth opening"
  std::vector<double> time_s;  // per frame
  std::vector<double> mimic;   // Mimic's activation (NaN: none)
  std::vector<double> observer;  // the observer's signal (NaN: no face)
};

// One panel per trace, stacked; `title` on top.
cv::Mat DrawFidelityPlot(const std::vector<FidelityTrace>& traces, const std::string& title);

}  // namespace mimic
