// The signed distance to a rectangle: the one of vsonar (the behaviour's
// body, the simulator's obstacles and footprints).
#pragma once

#include <algorithm>
#include <cmath>

namespace vsonar {

// Distance from (x, y) to the rectangle |x| <= half_x, |y| <= half_y: > 0
// outside (the Euclidean distance), <= 0 inside (minus the depth to its border).
inline double boxDistance(double x, double y, double half_x, double half_y) {
  const double dx = std::abs(x) - half_x, dy = std::abs(y) - half_y;
  return std::hypot(std::max(dx, 0.0), std::max(dy, 0.0)) + std::min(std::max(dx, dy), 0.0);
}

}  // namespace vsonar
