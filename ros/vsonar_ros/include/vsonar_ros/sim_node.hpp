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
//   in   cmd_vel   geometry_msgs/Twist; none for ~cmd_vel_timeout_s: the robot stops
//
// Time: the simulation follows the wall clock (× ~rate); stamps are the
// start's ros::Time plus the simulated time.
#pragma once

#include <geometry_msgs/Twist.h>
#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <memory>
#include <string>
#include <vector>

#include "vsonar/sim/closed_loop.hpp"

namespace vsonar_ros {

class SimNode {
 public:
  // Throws std::runtime_error with one line when the config, world or options are wrong.
  SimNode(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  void onTimer(const ros::WallTimerEvent&);
  void onCmdVel(const geometry_msgs::TwistConstPtr& msg);
  void publishFrame();
  void publishOdometry(const ros::Time& stamp);
  void publishWorldMarkers();

  ros::NodeHandle nh_, pnh_;
  std::unique_ptr<vsonar::sim::ClosedLoop> loop_;
  std::string encoding_ = "yuv422_yuy2";
  std::string world_frame_ = "world", odom_frame_ = "odom", base_frame_ = "base_footprint";
  std::string camera_frame_ = "camera_link", optical_frame_ = "camera_optical_frame";
  double rate_ = 1.0;
  double cmd_vel_timeout_s_ = 0.5;

  image_transport::ImageTransport it_;
  image_transport::CameraPublisher camera_pub_;
  ros::Publisher odom_pub_, true_scan_pub_, markers_pub_, collisions_pub_;
  ros::Subscriber cmd_sub_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  ros::WallTimer timer_;

  ros::Time start_stamp_;
  ros::WallTime start_wall_;
  ros::WallTime last_cmd_wall_;
  bool have_cmd_ = false;
  int frames_published_ = 0;
  ros::Time last_odom_stamp_;
  std::vector<double> truth_;
};

}  // namespace vsonar_ros
