#include "vsonar/behavior.hpp"

#include <algorithm>
#include <cmath>

namespace vsonar {

Status BehaviorOptions::validate() const {
  if (!(stop_avoid_dist_m >= 0.0) || !(max_avoid_dist_m > stop_avoid_dist_m) ||
      !std::isfinite(max_avoid_dist_m)) {
    return Error{"behavior: need 0 <= stop_avoid_dist_m < max_avoid_dist_m < inf"};
  }
  if (!(ahead_sigma_deg > 0.0)) return Error{"behavior.ahead_sigma_deg must be > 0"};
  if (!(max_speed_mps >= 0.0) || !(backup_speed_mps >= 0.0) || !(max_turn_rad_s >= 0.0)) {
    return Error{"behavior: speeds must be >= 0"};
  }
  return okStatus();
}

WanderCommand wander(const std::vector<double>& ranges, const BehaviorOptions& o) {
  constexpr double kPi = 3.14159265358979323846;
  const int n = static_cast<int>(ranges.size());
  const double sigma = o.ahead_sigma_deg * kPi / 180.0;
  double weighted = 0.0, weights = 0.0, left = 0.0, right = 0.0;
  for (int k = 0; k < n; ++k) {
    double angle = 2.0 * kPi * k / n;
    if (angle > kPi) angle -= 2.0 * kPi;
    const double r = ranges[static_cast<std::size_t>(k)];
    const double d = std::isfinite(r) ? std::clamp(r, 0.0, o.max_avoid_dist_m) : o.max_avoid_dist_m;
    const double w = std::exp(-angle * angle / (2.0 * sigma * sigma));
    weighted += w * d;
    weights += w;
    if (angle > 1e-9) left += o.max_avoid_dist_m - d;
    if (angle < -1e-9) right += o.max_avoid_dist_m - d;
  }
  WanderCommand c;
  const double avg = weights > 0.0 ? weighted / weights : o.max_avoid_dist_m;
  c.speed_fraction = (avg - o.stop_avoid_dist_m) / (o.max_avoid_dist_m - o.stop_avoid_dist_m);
  const double turn_dir = left + right > 0.0 ? (right - left) / (right + left) : 0.0;
  if (c.speed_fraction < 0.0) {  // too close: back up some, turning towards the free side
    c.backing_up = true;
    c.forward_mps = -o.backup_speed_mps;
    c.turn_rad_s = turn_dir * o.max_turn_rad_s;
    return c;
  }
  const double fraction = std::min(1.0, c.speed_fraction);
  c.forward_mps = fraction * o.max_speed_mps;
  c.turn_rad_s = turn_dir * (1.0 - fraction) * o.max_turn_rad_s;
  return c;
}

}  // namespace vsonar
