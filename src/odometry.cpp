#include "vsonar/odometry.hpp"

#include <cmath>

#include "vsonar/angles.hpp"

namespace vsonar {

const char* describe(OdometryEvent event) {
  switch (event) {
    case OdometryEvent::kFirst:
    case OdometryEvent::kMoved:
      return "";
    case OdometryEvent::kBackInTime:
      return "the stamp does not advance; sample skipped";
    case OdometryEvent::kNotFinite:
      return "a value is not finite; sample skipped";
    case OdometryEvent::kJump:
      return "the robot jumped; the model is cleared and tracking restarts here";
  }
  return "";
}

OdometryEvent OdometryTracker::update(double t, double x, double y, double theta,
                                      Eigen::Isometry2d& new_T_old) {
  if (!std::isfinite(t) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(theta)) {
    return OdometryEvent::kNotFinite;
  }
  if (started_ && !(t > t_)) return OdometryEvent::kBackInTime;
  Eigen::Isometry2d odom_T_new = Eigen::Isometry2d::Identity();
  odom_T_new.translate(Eigen::Vector2d(x, y));
  odom_T_new.rotate(theta);
  const bool first = !started_;
  const double step_m = std::hypot(x - x_, y - y_);
  const double step_rad = std::abs(wrapAngle(theta - theta_));
  new_T_old = odom_T_new.inverse() * odom_T_robot_;
  started_ = true;
  t_ = t;
  x_ = x;
  y_ = y;
  theta_ = theta;
  odom_T_robot_ = odom_T_new;
  if (first) return OdometryEvent::kFirst;
  if (step_m > options_.max_odometry_step_m || step_rad > options_.max_odometry_step_rad) {
    new_T_old = Eigen::Isometry2d::Identity();
    return OdometryEvent::kJump;
  }
  return OdometryEvent::kMoved;
}

OdometryEvent feedOdometry(OdometryTracker& tracker, RadialModel& model, double t, double x,
                           double y, double theta) {
  Eigen::Isometry2d new_T_old;
  const OdometryEvent e = tracker.update(t, x, y, theta, new_T_old);
  if (e == OdometryEvent::kMoved) {
    model.motionUpdate(new_T_old, t);
  } else if (e == OdometryEvent::kJump) {
    model.clear();
  }
  return e;
}

}  // namespace vsonar
