#include "vsonar/behavior.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "vsonar/angles.hpp"
#include "vsonar/box.hpp"

namespace vsonar {

Status BehaviorOptions::validate() const {
  if (!(stop_avoid_dist_m >= 0.0) || !(max_avoid_dist_m > stop_avoid_dist_m) ||
      !std::isfinite(max_avoid_dist_m)) {
    return Error{"behavior: need 0 <= stop_avoid_dist_m < max_avoid_dist_m < inf"};
  }
  // Every value finite and within a range a robot can have (docs/config.md):
  // a speed, size or time out of it is a typo, and would overflow the
  // footprint's cells and the sweep's steps downstream.
  auto within = [](double v, double lo, double hi) { return v >= lo && v <= hi; };
  if (!within(ahead_sigma_deg, 1e-6, 360.0)) {
    return Error{"behavior.ahead_sigma_deg must lie in (0, 360]"};
  }
  if (!within(max_speed_mps, 0.0, 10.0) || !within(backup_speed_mps, 0.0, 10.0) ||
      !within(max_turn_rad_s, 0.0, 20.0)) {
    return Error{"behavior: speeds must lie in [0, 10] m/s and max_turn_rad_s in [0, 20]"};
  }
  if (!within(body_length_m, 0.0, 10.0) || !within(body_width_m, 0.0, 10.0) ||
      !within(body_margin_m, 0.0, 10.0) || !within(corridor_stop_m, 0.0, 10.0)) {
    return Error{
        "behavior: body_length_m, body_width_m, body_margin_m and corridor_stop_m must lie in "
        "[0, 10] m"};
  }
  if (!std::isfinite(commit_below) || !std::isfinite(release_above) ||
      !std::isfinite(switch_above) || !(release_above >= commit_below) ||
      !within(min_turn_fraction, 0.0, 1.0)) {
    return Error{
        "behavior: need finite commit_below <= release_above and switch_above, and 0 <= "
        "min_turn_fraction <= 1"};
  }
  if (!within(safety_horizon_s, 0.0, 60.0)) {
    return Error{"behavior.safety_horizon_s must lie in [0, 60] s (0: off)"};
  }
  if (!within(max_blind_travel_m, 0.0, 1e3) || !within(stale_stop_s, 0.0, 3600.0)) {
    return Error{"behavior: max_blind_travel_m must lie in [0, 1000] m and stale_stop_s in [0, 3600] s"};
  }
  return okStatus();
}

namespace {

// Free length of the corridor the body sweeps, ahead (dir = +1) or behind (−1):
// the least x − L/2 of the points (from the ranges) with |y| <= W/2 + margin.
double corridorClear(const std::vector<double>& ranges, const BehaviorOptions& o, double dir) {
  const int n = static_cast<int>(ranges.size());
  const double half_w = 0.5 * o.body_width_m + o.body_margin_m, half_l = 0.5 * o.body_length_m;
  double clear = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    const double r = ranges[static_cast<std::size_t>(k)];
    if (!std::isfinite(r)) continue;
    const double angle = 2.0 * kPi * k / n;
    const double x = dir * r * std::cos(angle), y = r * std::sin(angle);
    if (x > 0.0 && std::abs(y) <= half_w) clear = std::min(clear, x - half_l);
  }
  return clear;
}

// The least distance from the body (its footprint grown by nothing) to any
// ranged point while the command (v, w) runs for `horizon_s`, sampled in 8
// steps; the distance at the start too.
struct Sweep {
  double start = std::numeric_limits<double>::infinity();
  double least = std::numeric_limits<double>::infinity();
};

Sweep sweep(const std::vector<double>& ranges, const BehaviorOptions& o, double v, double w,
            double horizon_s) {
  constexpr int kSteps = 8;
  const int n = static_cast<int>(ranges.size());
  const double half_l = 0.5 * o.body_length_m, half_w = 0.5 * o.body_width_m;
  Sweep out;
  for (int k = 0; k < n; ++k) {
    const double r = ranges[static_cast<std::size_t>(k)];
    if (!std::isfinite(r) || r > o.max_avoid_dist_m) continue;
    const double angle = 2.0 * kPi * k / n;
    const double px = r * std::cos(angle), py = r * std::sin(angle);
    out.start = std::min(out.start, boxDistance(px, py, half_l, half_w));
    for (int s = 1; s <= kSteps; ++s) {
      const double t = horizon_s * s / kSteps, th = w * t;
      // The pose after t of the arc (v, w), then the point in that pose's frame.
      const double bx = std::abs(w) > 1e-9 ? v / w * std::sin(th) : v * t;
      const double by = std::abs(w) > 1e-9 ? v / w * (1.0 - std::cos(th)) : 0.0;
      const double c = std::cos(th), sn = std::sin(th);
      const double qx = c * (px - bx) + sn * (py - by), qy = -sn * (px - bx) + c * (py - by);
      out.least = std::min(out.least, boxDistance(qx, qy, half_l, half_w));
    }
  }
  return out;
}

// A command is safe when it keeps the body body_margin_m clear of every known
// point for the horizon, or at least does not bring it closer than it is.
bool safe(const std::vector<double>& ranges, const BehaviorOptions& o, double v, double w) {
  const Sweep s = sweep(ranges, o, v, w, o.safety_horizon_s);
  return s.least >= o.body_margin_m || s.least >= s.start - 1e-4;
}

// The paper's rule and vsonar's additions; `commit` false: no commitment.
WanderCommand wanderWith(const std::vector<double>& ranges, const BehaviorOptions& o,
                         WanderState& state, bool commit) {
  const int n = static_cast<int>(ranges.size());
  const double sigma = degToRad(o.ahead_sigma_deg);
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
  const bool body = o.body_length_m > 0.0 || o.body_width_m > 0.0;
  c.corridor_clear_m = std::numeric_limits<double>::infinity();
  if (body) {
    c.corridor_clear_m = corridorClear(ranges, o, 1.0);
    const double span = o.max_avoid_dist_m - 0.5 * o.body_length_m - o.corridor_stop_m;
    if (std::isfinite(c.corridor_clear_m) && span > 0.0) {
      c.speed_fraction =
          std::min(c.speed_fraction, (c.corridor_clear_m - o.corridor_stop_m) / span);
    }
  }
  double turn_dir = left + right > 0.0 ? (right - left) / (right + left) : 0.0;
  if (state.turn_sign != 0 && c.speed_fraction > o.release_above) state.turn_sign = 0;
  // The paper's rule says clearly the other way (something came up on the
  // committed side): follow it.
  if (state.turn_sign != 0 && state.turn_sign * turn_dir < -o.switch_above)
    state.turn_sign = -state.turn_sign;
  if (commit && state.turn_sign == 0 && c.speed_fraction < o.commit_below) {
    state.turn_sign = turn_dir >= 0.0 ? 1 : -1;  // a tie turns left
  }
  if (state.turn_sign != 0) {
    turn_dir = state.turn_sign * std::max(std::abs(turn_dir), o.min_turn_fraction);
  }
  c.turn_sign = state.turn_sign;
  if (c.speed_fraction < 0.0) {  // too close: back up some, turning towards the free side
    c.backing_up = true;
    const bool blocked_behind = body && corridorClear(ranges, o, -1.0) < o.body_margin_m;
    c.forward_mps = blocked_behind ? 0.0 : -o.backup_speed_mps;
    c.turn_rad_s = (state.turn_sign != 0 ? state.turn_sign : turn_dir) * o.max_turn_rad_s;
  } else {
    const double fraction = std::min(1.0, c.speed_fraction);
    c.forward_mps = fraction * o.max_speed_mps;
    c.turn_rad_s = turn_dir * (1.0 - fraction) * o.max_turn_rad_s;
  }
  if (!body || o.safety_horizon_s <= 0.0 || safe(ranges, o, c.forward_mps, c.turn_rad_s)) return c;
  // The command would sweep the body into something it knows of (beside it,
  // where the camera does not look): the first safe one of turning in place
  // either way (the committed way first), backing up straight, standing still.
  const int sign = state.turn_sign != 0 ? state.turn_sign : (turn_dir >= 0.0 ? 1 : -1);
  const double candidates[4][2] = {{0.0, sign * o.max_turn_rad_s},
                                   {0.0, -sign * o.max_turn_rad_s},
                                   {-o.backup_speed_mps, 0.0},
                                   {0.0, 0.0}};
  for (const auto& [v, w] : candidates) {
    if (!safe(ranges, o, v, w)) continue;
    c.forward_mps = v;
    c.turn_rad_s = w;
    c.backing_up = v < 0.0;
    if (w * sign < 0.0) state.turn_sign = -sign;
    c.turn_sign = state.turn_sign;
    c.guarded = true;
    return c;
  }
  return c;
}

}  // namespace

WanderCommand wander(const std::vector<double>& ranges, const BehaviorOptions& o) {
  WanderState none;
  return wanderWith(ranges, o, none, false);
}

WanderCommand wander(const std::vector<double>& ranges, const BehaviorOptions& o,
                     WanderState& state) {
  return wanderWith(ranges, o, state, true);
}

}  // namespace vsonar
