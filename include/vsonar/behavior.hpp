// The wander behaviour (SPEC §2.7, the paper's section IV): walk fast while the
// way ahead is clear, slow down as it gets crowded, turn away from the side
// whose obstacles are closer, back up when too close.
//
//   d_k     = range of slice k over the avoid set, bounded to [0, max_avoid_dist_m]
//   avg     = Σ w_k d_k / Σ w_k,   w_k = exp(-θ_k² / 2σ²)  (Gaussian on straight ahead)
//   speed   = (avg − stop) / (max − stop)        the fraction of full forward speed
//   turn    = (right − left) / (right + left)    × the fraction left for turning
//   left/right penalty = Σ (max − d_k) over the slices on that side
//
// Two additions of vsonar's, both off when their options are 0 (docs/algorithm.md §7):
// - The body: the robot's footprint (body_length_m × body_width_m about its
//   origin). The paper's average ahead barely notices a thin pole straight
//   ahead; the corridor the body sweeps walking forward also bounds the speed,
//   and backing up stops when the corridor behind is blocked.
// - Commitment (WanderState): once the way ahead is crowded, the robot keeps
//   turning the way it chose until it is clear again. The paper's turn is
//   ≈ 0 between two equal obstacles (a corner, a gap too narrow) and the robot
//   would walk into them.
// - The sweep check: the command's arc over safety_horizon_s must keep the body
//   body_margin_m clear of every point of the model (objects beside the body
//   are only known from when they were ahead); if not, the first safe of: turn
//   in place (committed way, then the other), back up straight, stand still.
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
  // The body's footprint, centred on the robot's origin; 0: a point robot (the paper).
  double body_length_m = 0.0;
  double body_width_m = 0.0;
  // Kept free around the body by the sweep check (and the corridor behind).
  double body_margin_m = 0.05;
  // Forward speed is 0 when the corridor ahead is this short. Make it at least
  // the camera's blind zone ahead of the body: an object that reaches into it
  // is only seen at the edge of the view, farther than it is.
  double corridor_stop_m = 0.05;
  // Commit to a turn direction when the speed fraction falls below commit_below,
  // release it once it is above release_above; committed, turn at least
  // min_turn_fraction of max_turn_rad_s times the fraction left for turning.
  double commit_below = 0.6;
  double release_above = 0.95;
  double min_turn_fraction = 0.5;
  // Committed, switch sides when the paper's turn says the other way by more than this.
  double switch_above = 0.3;
  // The body's sweep is checked this far ahead (s): a command that would bring
  // it closer than body_margin_m to a known point is replaced (0: no check).
  double safety_horizon_s = 0.6;
  // Walking on old knowledge (frames dropped or late, VisualSonar::command):
  // the forward speed is at most max_blind_travel_m per (age of the last
  // vision + the interval between frames), and the robot stands still once the
  // last vision is older than stale_stop_s (either 0: off).
  double max_blind_travel_m = 0.05;
  double stale_stop_s = 1.5;
  // Object types the robot avoids (others, e.g. stripes and the ball, it walks over or through).
  std::vector<std::string> avoid_types;

  Status validate() const;
};

// What wander keeps between commands: the turn direction it committed to
// (+1 left, −1 right, 0 none).
struct WanderState {
  int turn_sign = 0;
};

struct WanderCommand {
  double forward_mps = 0.0;     // > 0 forward, < 0 backing up
  double turn_rad_s = 0.0;      // > 0 turns left (counter-clockwise)
  double speed_fraction = 0.0;  // (avg − stop) / (max − stop), before clamping to [0, 1]
  bool backing_up = false;
  double corridor_clear_m = 0.0;  // free length ahead of the body (+inf: nothing seen)
  int turn_sign = 0;              // the committed direction, 0 none
  bool guarded = false;           // replaced by the body's sweep check
};

// One command from the nearest range per slice (slice k at angle k · 2π / n,
// as RadialModel::nearestRanges gives them; +inf or NaN: nothing known).
WanderCommand wander(const std::vector<double>& ranges, const BehaviorOptions& options,
                     WanderState& state);
// Without state: the paper's behaviour for one command (no commitment).
WanderCommand wander(const std::vector<double>& ranges, const BehaviorOptions& options);

}  // namespace vsonar
