// The wander behaviour (SPEC §2.7, the paper's section IV): walk fast while the
// way ahead is clear, slow down as it gets crowded, turn away from the side
// whose obstacles are closer, back up when too close.
//
//   d_k     = range of slice k over the avoid set, bounded to [0, max_avoid_dist_m]
//   avg     = Σ w_k d_k / Σ w_k,   w_k = exp(-θ_k² / 2σ²)  (Gaussian on straight ahead)
//   speed   = (avg − stop) / (max − stop)        the fraction of full forward speed
//   turn    = (right − left) / (right + left)    × the fraction left for turning
//   left/right penalty = Σ (max − d_k) over the slices on that side
#pragma once

#include <string>
#include <vector>

#include "vsonar/result.hpp"

namespace vsonar {

struct BehaviorOptions {
  // Obstacles farther than this are ignored.
  double max_avoid_dist_m = 1.0;
  // Closer than this on average ahead: back up.
  double stop_avoid_dist_m = 0.25;
  // Width of the Gaussian weighting around straight ahead.
  double ahead_sigma_deg = 30.0;
  double max_speed_mps = 0.2;  // the paper's AIBO walks ~0.2 m/s
  double backup_speed_mps = 0.08;
  double max_turn_rad_s = 1.0;
  // Object types the robot avoids (others, e.g. stripes and the ball, it walks over or through).
  std::vector<std::string> avoid_types;

  Status validate() const;
};

struct WanderCommand {
  double forward_mps = 0.0;     // > 0 forward, < 0 backing up
  double turn_rad_s = 0.0;      // > 0 turns left (counter-clockwise)
  double speed_fraction = 0.0;  // (avg − stop) / (max − stop), before clamping to [0, 1]
  bool backing_up = false;
};

// One command from the nearest range per slice (slice k at angle k · 2π / n,
// as RadialModel::nearestRanges gives them; +inf or NaN: nothing known).
WanderCommand wander(const std::vector<double>& ranges, const BehaviorOptions& options);

}  // namespace vsonar
