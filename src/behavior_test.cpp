#include "vsonar/behavior.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "vsonar/angles.hpp"
#include "vsonar/box.hpp"

namespace vsonar {
namespace {

constexpr int kSlices = 72;  // 5 degrees
const double kInf = std::numeric_limits<double>::infinity();

// Ranges with an obstacle at `range` over slices whose angle (deg) is in [from, to].
std::vector<double> withObstacle(double from_deg, double to_deg, double range) {
  std::vector<double> r(kSlices, kInf);
  for (int k = 0; k < kSlices; ++k) {
    double a = 5.0 * k;
    if (a > 180) a -= 360;
    if (a >= from_deg && a <= to_deg) r[static_cast<std::size_t>(k)] = range;
  }
  return r;
}

// The one rectangle distance: Euclidean outside (to an edge, to a corner),
// minus the depth inside.
TEST(BoxDistance, OutsideInsideAndCorners) {
  EXPECT_DOUBLE_EQ(boxDistance(2.0, 0.0, 1.0, 0.5), 1.0);   // beyond the end
  EXPECT_DOUBLE_EQ(boxDistance(0.0, -1.5, 1.0, 0.5), 1.0);  // beside it
  EXPECT_DOUBLE_EQ(boxDistance(4.0, 4.5, 1.0, 0.5), 5.0);   // off a corner: 3-4-5
  EXPECT_DOUBLE_EQ(boxDistance(0.0, 0.0, 1.0, 0.5), -0.5);  // centre: the nearer border
  EXPECT_DOUBLE_EQ(boxDistance(0.9, 0.0, 1.0, 0.5), -0.1);
  EXPECT_DOUBLE_EQ(boxDistance(1.0, 0.5, 1.0, 0.5), 0.0);   // on the corner
}

TEST(Wander, FreeMeansFullSpeedStraight) {
  const BehaviorOptions o;
  const WanderCommand c = wander(std::vector<double>(kSlices, kInf), o);
  EXPECT_DOUBLE_EQ(c.forward_mps, o.max_speed_mps);
  EXPECT_DOUBLE_EQ(c.turn_rad_s, 0.0);
  EXPECT_FALSE(c.backing_up);
  // Unknown (NaN) and far obstacles are no reason to slow down either.
  std::vector<double> far(kSlices, std::numeric_limits<double>::quiet_NaN());
  far[0] = 3.0;
  EXPECT_DOUBLE_EQ(wander(far, o).forward_mps, o.max_speed_mps);
}

TEST(Wander, ObstacleOnTheLeftTurnsRight) {
  const WanderCommand c = wander(withObstacle(10, 60, 0.5), {});
  EXPECT_LT(c.turn_rad_s, 0.0);  // clockwise: right
  EXPECT_GT(c.forward_mps, 0.0);
  EXPECT_LT(c.forward_mps, BehaviorOptions{}.max_speed_mps);  // slows down
  const WanderCommand r = wander(withObstacle(-60, -10, 0.5), {});
  EXPECT_GT(r.turn_rad_s, 0.0);  // mirror image: left
  EXPECT_NEAR(r.turn_rad_s, -c.turn_rad_s, 1e-12);
}

TEST(Wander, BlockedBacksUp) {
  const WanderCommand c = wander(withObstacle(-45, 40, 0.1), {});
  EXPECT_TRUE(c.backing_up);
  EXPECT_LT(c.forward_mps, 0.0);
  EXPECT_GT(c.turn_rad_s, 0.0);  // more blocked on the right (-45) than on the left (40)
}

TEST(Wander, SpeedFollowsThePapersFraction) {
  BehaviorOptions o;
  o.ahead_sigma_deg = 1e-3;  // only straight ahead counts
  const WanderCommand c = wander(withObstacle(0, 0, 0.625), o);
  EXPECT_NEAR(c.speed_fraction, (0.625 - 0.25) / (1.0 - 0.25), 1e-9);
  EXPECT_NEAR(c.forward_mps, c.speed_fraction * o.max_speed_mps, 1e-12);
  EXPECT_DOUBLE_EQ(c.turn_rad_s, 0.0);  // straight ahead is neither side
}

// The ERS-7's footprint, as the RoboCup preset has it.
BehaviorOptions withBody() {
  BehaviorOptions o;
  o.body_length_m = 0.2;
  o.body_width_m = 0.15;
  return o;
}

// Ranges with a point obstacle at (x, y) in the robot frame, in its slice.
std::vector<double> withPoint(double x, double y, std::vector<double> r = {}) {
  if (r.empty()) r.assign(kSlices, kInf);
  double a = radToDeg(std::atan2(y, x));
  if (a < 0) a += 360;
  r[static_cast<std::size_t>(std::lround(a / 5.0)) % kSlices] = std::hypot(x, y);
  return r;
}

TEST(Wander, ThinPoleAheadStopsTheBodyNotThePapersAverage) {
  // A pole 0.2 m ahead fills one slice: the paper's weighted average hardly
  // notices; the corridor the body sweeps does.
  const std::vector<double> pole = withPoint(0.2, 0.0);
  EXPECT_GT(wander(pole, {}).speed_fraction, 0.8);
  const WanderCommand c = wander(pole, withBody());
  EXPECT_NEAR(c.corridor_clear_m, 0.1, 1e-9);  // 0.2 less half the body's 0.2 m length
  EXPECT_LT(c.speed_fraction, 0.1);
  EXPECT_LT(c.forward_mps, 0.1 * withBody().max_speed_mps + 1e-12);
  // Beside the corridor it is no reason to slow down.
  EXPECT_GT(wander(withPoint(0.2, 0.2), withBody()).speed_fraction, 0.8);
}

TEST(Wander, CommitsToOneSideInACorner) {
  // Two equal obstacles either side ahead (a corner): the paper's turn is 0 and
  // the robot walks on; committed, it turns one way and keeps turning that way
  // while the corner, seen from each new heading, tilts the balance a little.
  const std::vector<double> corner = [] {
    std::vector<double> r = withObstacle(-50, -15, 0.35);
    const std::vector<double> l = withObstacle(15, 50, 0.35);
    for (int k = 0; k < kSlices; ++k) r[k] = std::min(r[k], l[k]);
    return r;
  }();
  EXPECT_NEAR(wander(corner, {}).turn_rad_s, 0.0, 1e-12);
  BehaviorOptions o;
  WanderState state;
  const WanderCommand first = wander(corner, o, state);
  EXPECT_EQ(first.turn_sign, 1);  // a tie turns left
  EXPECT_GT(first.turn_rad_s, 0.0);
  std::vector<double> tilted = corner;
  tilted[static_cast<std::size_t>(kSlices - 4)] = 0.3;  // a little more on the right
  tilted[4] = 0.4;
  EXPECT_GT(wander(tilted, {}).turn_rad_s, 0.0);
  tilted = corner;
  tilted[4] = 0.3;  // a little more on the left: the paper would turn right now
  EXPECT_LT(wander(tilted, {}).turn_rad_s, 0.0);
  const WanderCommand second = wander(tilted, o, state);
  EXPECT_EQ(second.turn_sign, 1);
  EXPECT_GT(second.turn_rad_s, 0.0);
  // Clear again: the commitment is released.
  wander(std::vector<double>(kSlices, kInf), o, state);
  EXPECT_EQ(state.turn_sign, 0);
}

TEST(Wander, CommitmentFollowsAClearlyOppositeTurn) {
  BehaviorOptions o;
  WanderState state;
  state.turn_sign = 1;
  // Crowded on the left only: the paper says right, strongly.
  const WanderCommand c = wander(withObstacle(10, 80, 0.3), o, state);
  EXPECT_EQ(state.turn_sign, -1);
  EXPECT_LT(c.turn_rad_s, 0.0);
}

TEST(Wander, SweepCheckKeepsTheBodyOffWhatIsBesideIt) {
  // A wall ahead on the right makes the paper turn left; something 5 cm off the
  // body's left flank (known from when it was ahead) would be hit by that turn.
  const BehaviorOptions o = withBody();
  std::vector<double> r = withObstacle(-40, -5, 0.45);
  const WanderCommand free_left = wander(r, o);
  EXPECT_GT(free_left.turn_rad_s, 0.0);
  EXPECT_FALSE(free_left.guarded);
  r = withPoint(0.08, 0.115, r);  // the front-left corner is at (0.1, 0.075)
  WanderState state;
  const WanderCommand c = wander(r, o, state);
  EXPECT_TRUE(c.guarded);
  EXPECT_LE(c.turn_rad_s, 0.0);  // not into it
  // Whatever it does, the body stays as clear of the point as it was.
  const double dt = 0.6 / 8;
  double x = 0, y = 0, th = 0, least = 1e9;
  for (int s = 0; s < 8; ++s) {
    th += c.turn_rad_s * dt;
    x += c.forward_mps * dt * std::cos(th);
    y += c.forward_mps * dt * std::sin(th);
    const double px = std::cos(th) * (0.08 - x) + std::sin(th) * (0.115 - y);
    const double py = -std::sin(th) * (0.08 - x) + std::cos(th) * (0.115 - y);
    least = std::min(least, std::max(std::abs(px) - 0.1, std::abs(py) - 0.075));
  }
  EXPECT_GT(least, 0.03);
}

TEST(Wander, DoesNotBackIntoWhatIsBehind) {
  const BehaviorOptions o = withBody();
  std::vector<double> r = withObstacle(-45, 40, 0.12);  // blocked ahead
  EXPECT_TRUE(wander(r, o).backing_up);
  EXPECT_LT(wander(r, o).forward_mps, 0.0);
  r = withPoint(-0.13, 0.0, r);  // and 3 cm behind the body
  const WanderCommand c = wander(r, o);
  EXPECT_GE(c.forward_mps, 0.0);
}

TEST(Wander, OptionsAreChecked) {
  BehaviorOptions o;
  o.stop_avoid_dist_m = 2.0;
  EXPECT_FALSE(o.validate().ok());
  EXPECT_TRUE(BehaviorOptions{}.validate().ok());
  BehaviorOptions b;
  b.body_width_m = -0.1;
  EXPECT_FALSE(b.validate().ok());
  BehaviorOptions h;
  h.commit_below = 0.99;  // above release_above
  EXPECT_FALSE(h.validate().ok());
}

// Issue 15: speeds, sizes and times out of any robot's range (1e308, inf, NaN)
// are refused at load: they once overflowed the simulator's footprint cells.
TEST(Wander, OptionsMustBeFiniteAndWithinARobotsRange) {
  auto bad = [](auto set) {
    BehaviorOptions o;
    set(o);
    return !o.validate().ok();
  };
  const double inf = std::numeric_limits<double>::infinity(), nan = std::nan("");
  EXPECT_TRUE(bad([](BehaviorOptions& o) { o.max_speed_mps = 1e308; }));
  EXPECT_TRUE(bad([&](BehaviorOptions& o) { o.backup_speed_mps = inf; }));
  EXPECT_TRUE(bad([](BehaviorOptions& o) { o.max_turn_rad_s = 25; }));
  EXPECT_TRUE(bad([&](BehaviorOptions& o) { o.body_length_m = inf; }));
  EXPECT_TRUE(bad([](BehaviorOptions& o) { o.corridor_stop_m = 11; }));
  EXPECT_TRUE(bad([&](BehaviorOptions& o) { o.safety_horizon_s = nan; }));
  EXPECT_TRUE(bad([](BehaviorOptions& o) { o.safety_horizon_s = -1; }));
  EXPECT_TRUE(bad([&](BehaviorOptions& o) { o.switch_above = nan; }));
  EXPECT_TRUE(bad([&](BehaviorOptions& o) { o.stale_stop_s = inf; }));
  EXPECT_FALSE(bad([](BehaviorOptions& o) {  // the largest values taken
    o.max_speed_mps = o.backup_speed_mps = 10;
    o.body_length_m = o.body_width_m = 10;
    o.safety_horizon_s = 60;
  }));
}

}  // namespace
}  // namespace vsonar
