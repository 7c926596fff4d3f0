// The simulator's robot under ROS: what a real robot's drivers would publish,
// so that the vsonar node (and anything else) runs without a robot.
//
//   out  camera/image_raw, camera/camera_info   the rendered camera (~encoding)
//   out  tf        world → odom (so that world → base_footprint is the truth),
//                  odom → base_footprint (the odometry, with its noise),
//                  base_footprint → camera_link (the panning head, at each frame),
//                  camera_link → camera_optical_frame (static)
//   out  odom      nav_msgs/Odometry, the same odometry
//   out  ~true_scan        sensor_msgs/LaserScan of the exact ranges of the avoid
//                          set on the model's grid at each frame (for tests, rviz)
//   out  ~world_markers    the world's objects (latched, frame world)
//   out  ~collisions       std_msgs/Int32, contacts of the body so far, per frame
//   out  /clock    rosgraph_msgs/Clock, the simulated time, when /use_sim_time is set
//   in   cmd_vel   geometry_msgs/Twist; none for ~cmd_vel_timeout_s (simulated): the robot stops
//   in   scan      under ~lockstep: the sonar's scan of each frame
//
// Time: stamps are the wall clock at the start plus the simulated time, which
// runs at most ~rate times as fast as the wall clock. Under /use_sim_time the
// node publishes that time on /clock, so that every node's ros::Time is the
// simulation's. Under ~lockstep the world waits, after each frame, for the
// scan with that frame's stamp (or ~lockstep_timeout_s of wall time, for a
// frame the sonar skipped): however busy the CPU, the sonar sees every frame,
// and the command it sends for a frame reaches the robot within about a frame
// (cmd_vel and scan are two topics; ROS does not order them). Lockstep and a
// ~rate other than 1 need /use_sim_time (vsonar.launch sim:=true sets both).
#pragma once

#include <geometry_msgs/Twist.h>
#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <memory>
#include <string>
#include <vector>

#include "vsonar/sim/arena.hpp"
#include "vsonar/sim/closed_loop.hpp"

namespace vsonar_ros {

// The simulator's world from sim_node's parameters: the ~world file, or the
// paper's arena with random clutter from ~seed (~obstacles, ~moving_robots,
// ~mats). A clear error for counts out of range, for ~mats with a ~world (a
// file says its own, clutter.mats) and for a bad file; its warnings in
// `warnings`.
struct SimWorldParams {
  std::string world;
  unsigned seed = 1;
  int obstacles = vsonar::sim::ArenaOptions{}.obstacles;
  int moving_robots = 0;
  int mats = 0;
};
vsonar::Result<vsonar::sim::World> makeSimWorld(const SimWorldParams& params,
                                                const vsonar::sim::RobotOptions& robot,
                                                std::vector<std::string>& warnings);

class SimNode {
 public:
  // Throws std::runtime_error with one line when the config, world or options are wrong.
  SimNode(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  void onTimer(const ros::WallTimerEvent&);
  void onCmdVel(const geometry_msgs::TwistConstPtr& msg);
  void onScan(const sensor_msgs::LaserScanConstPtr& scan);
  void advance();  // steps the world to the wall clock's target, or to the next frame
  void release();  // the frame awaited in lockstep is answered (or given up)
  void publishClock();
  bool publishFrame();  // false: the image could not be made (nothing published)
  void publishOdometry(const ros::Time& stamp);
  void publishWorldMarkers();

  ros::NodeHandle nh_, pnh_;
  std::unique_ptr<vsonar::sim::ClosedLoop> loop_;
  std::string encoding_ = "yuv422_yuy2";
  std::string world_frame_ = "world", odom_frame_ = "odom", base_frame_ = "base_footprint";
  std::string camera_frame_ = "camera_link", optical_frame_ = "camera_optical_frame";
  double rate_ = 1.0;
  double cmd_vel_timeout_s_ = 0.5;
  bool lockstep_ = false;
  double lockstep_timeout_s_ = 2.0;

  image_transport::ImageTransport it_;
  image_transport::CameraPublisher camera_pub_;
  ros::Publisher odom_pub_, true_scan_pub_, markers_pub_, collisions_pub_, clock_pub_;
  ros::Subscriber cmd_sub_, scan_sub_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  ros::WallTimer timer_;

  ros::Time start_stamp_;
  ros::WallTime start_wall_;
  double last_cmd_s_ = 0.0;  // simulated time of the last cmd_vel
  bool have_cmd_ = false;
  bool awaiting_ = false;  // lockstep: a frame published, its scan not yet back
  ros::Time awaiting_stamp_;
  ros::WallTime awaiting_since_;
  int frames_published_ = 0;
  ros::Time last_odom_stamp_;
  std::vector<double> truth_;
};

}  // namespace vsonar_ros
