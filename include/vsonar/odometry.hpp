// Odometry into motion updates: the robot's pose in its odometry frame at each
// stamp becomes the motion `new_T_old` that RadialModel::motionUpdate takes
// (SPEC §2.6). Bad samples are recognised here, once, for every front end
// (`vsonar run`, the simulator, the ROS node):
//
//   a stamp that does not advance   the sample is skipped (the model is not moved back in time)
//   a value that is not finite      the sample is skipped
//   a step longer than model.max_odometry_step_m, or a turn larger than
//   model.max_odometry_step_rad     odometry was reset or jumped: the caller should
//                                   clear the model; tracking restarts from the sample
#pragma once

#include <Eigen/Geometry>

#include "vsonar/model_options.hpp"
#include "vsonar/radial_model.hpp"

namespace vsonar {

enum class OdometryEvent {
  kFirst,       // the first good sample: tracking starts, nothing moves
  kMoved,       // new_T_old holds the motion since the previous good sample
  kBackInTime,  // skipped: the stamp is not after the previous good one
  kNotFinite,   // skipped: t, x, y or theta is NaN or infinite
  kJump,        // the step was too long: tracking restarts here, clear the model
};

// A line for people: what happened and what was done about it ("" for kFirst / kMoved).
const char* describe(OdometryEvent event);

class OdometryTracker {
 public:
  explicit OdometryTracker(const ModelOptions& options = {}) : options_(options) {}

  // One sample of the robot's pose (x, y, theta) in the odometry frame at `t`.
  OdometryEvent update(double t, double x, double y, double theta, Eigen::Isometry2d& new_T_old);

  bool started() const { return started_; }
  double lastTime() const { return t_; }
  // odom_T_robot at the last good sample.
  const Eigen::Isometry2d& pose() const { return odom_T_robot_; }
  double lastX() const { return x_; }
  double lastY() const { return y_; }
  double lastTheta() const { return theta_; }

 private:
  ModelOptions options_;
  bool started_ = false;
  double t_ = 0.0, x_ = 0.0, y_ = 0.0, theta_ = 0.0;
  Eigen::Isometry2d odom_T_robot_ = Eigen::Isometry2d::Identity();
};

// One odometry sample (the robot's pose in the odometry frame at t) into the
// model, the way every integration feeds it (vsonar run, the simulator, the
// ROS node): the step since the previous good sample moves the model's points
// (the motion update, paper Figure 4); a jump clears the model (tracking
// restarts there); a sample back in time or not finite changes nothing.
// Returns what happened (describe() words the ones worth a warning).
OdometryEvent feedOdometry(OdometryTracker& tracker, RadialModel& model, double t, double x,
                           double y, double theta);

}  // namespace vsonar
