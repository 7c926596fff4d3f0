#include "vsonar/odometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "vsonar/angles.hpp"

namespace vsonar {
namespace {

TEST(Odometry, MotionIsTheInverseOfTheRobotsStep) {
  OdometryTracker o;
  Eigen::Isometry2d m;
  EXPECT_EQ(o.update(0.0, 1.0, 2.0, kPi / 2, m), OdometryEvent::kFirst);
  // Facing +y of the odometry frame, the robot walks 0.1 m forward (to y = 2.1).
  ASSERT_EQ(o.update(0.1, 1.0, 2.1, kPi / 2, m), OdometryEvent::kMoved);
  // A point 1 m ahead of it before is 0.9 m ahead now.
  const Eigen::Vector2d p = m * Eigen::Vector2d(1.0, 0.0);
  EXPECT_NEAR(p.x(), 0.9, 1e-12);
  EXPECT_NEAR(p.y(), 0.0, 1e-12);
  // Turning 0.2 rad left: a point straight ahead is now to the right.
  ASSERT_EQ(o.update(0.2, 1.0, 2.1, kPi / 2 + 0.2, m), OdometryEvent::kMoved);
  const Eigen::Vector2d q = m * Eigen::Vector2d(1.0, 0.0);
  EXPECT_NEAR(std::atan2(q.y(), q.x()), -0.2, 1e-12);
}

TEST(Odometry, BadSamplesAreSkippedAndTrackingGoesOn) {
  OdometryTracker o;
  Eigen::Isometry2d m;
  ASSERT_EQ(o.update(1.0, 0.0, 0.0, 0.0, m), OdometryEvent::kFirst);
  EXPECT_EQ(o.update(0.5, 0.1, 0.0, 0.0, m), OdometryEvent::kBackInTime);
  EXPECT_EQ(o.update(1.0, 0.1, 0.0, 0.0, m), OdometryEvent::kBackInTime);  // not after
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(o.update(1.1, nan, 0.0, 0.0, m), OdometryEvent::kNotFinite);
  EXPECT_EQ(o.update(nan, 0.1, 0.0, 0.0, m), OdometryEvent::kNotFinite);
  EXPECT_EQ(o.update(1.2, 0.0, 0.0, std::numeric_limits<double>::infinity(), m),
            OdometryEvent::kNotFinite);
  EXPECT_DOUBLE_EQ(o.lastTime(), 1.0);  // skipped samples left no trace
  ASSERT_EQ(o.update(1.3, 0.05, 0.0, 0.0, m), OdometryEvent::kMoved);
  EXPECT_NEAR((m * Eigen::Vector2d(1.0, 0.0)).x(), 0.95, 1e-12);
  EXPECT_STRNE(describe(OdometryEvent::kBackInTime), "");
}

TEST(Odometry, AJumpRestartsTracking) {
  ModelOptions opts;
  OdometryTracker o(opts);
  Eigen::Isometry2d m;
  ASSERT_EQ(o.update(0.0, 0.0, 0.0, 0.0, m), OdometryEvent::kFirst);
  EXPECT_EQ(o.update(0.03, 3.0, 1.0, 0.0, m), OdometryEvent::kJump);
  EXPECT_TRUE(m.isApprox(Eigen::Isometry2d::Identity()));
  // Tracking goes on from the new place.
  ASSERT_EQ(o.update(0.06, 3.01, 1.0, 0.0, m), OdometryEvent::kMoved);
  EXPECT_NEAR((m * Eigen::Vector2d(1.0, 0.0)).x(), 0.99, 1e-12);
  // Heading jumps too; across ±pi is not a jump.
  EXPECT_EQ(o.update(0.09, 3.01, 1.0, 2.0, m), OdometryEvent::kJump);
  ASSERT_EQ(o.update(0.1, 3.01, 1.0, kPi - 0.05, m), OdometryEvent::kJump);  // 1.09 rad
  EXPECT_EQ(o.update(0.2, 3.01, 1.0, -kPi + 0.05, m), OdometryEvent::kMoved);
  ModelOptions bad;
  bad.max_odometry_step_m = 0.0;
  EXPECT_FALSE(bad.validate().ok());
}

}  // namespace
}  // namespace vsonar
