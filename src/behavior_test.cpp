#include "vsonar/behavior.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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

TEST(Wander, OptionsAreChecked) {
  BehaviorOptions o;
  o.stop_avoid_dist_m = 2.0;
  EXPECT_FALSE(o.validate().ok());
  EXPECT_TRUE(BehaviorOptions{}.validate().ok());
}

}  // namespace
}  // namespace vsonar
