// Pictures and JSON of the simulator's closed loop (`vsonar sim`, SPEC §4-5).
#pragma once

#include <string>
#include <vector>

#include "vsonar/io/image_io.hpp"
#include "vsonar/sim/closed_loop.hpp"

namespace vsonar::io {

// The paper's Figure 7: the world from above (floor, floor regions, obstacles in
// their surface colours), the robot's path, an arrow at its end, and a cross
// where it touched something. `pixels_per_m` 150 draws the paper's arena ~650 px wide.
RgbImage drawPath(const sim::ClosedLoop& loop, double pixels_per_m = 150.0);

// metrics.json of one run; summary.json of several ("runs" and "aggregate").
std::string metricsJson(const sim::RunMetrics& m);
std::string summaryJson(const std::vector<sim::RunMetrics>& runs);

}  // namespace vsonar::io
