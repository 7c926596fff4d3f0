// sim_node: the vsonar simulator's robot under ROS (see sim_node.hpp for its topics).
#include <ros/ros.h>

#include <exception>

#include "vsonar_ros/sim_node.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "vsonar_sim");
  // Alive until the end: with the last handle gone ROS shuts down, and a
  // constructor's error would leave no FATAL line (it did, before 2026-12-21).
  ros::NodeHandle nh, pnh("~");
  try {
    vsonar_ros::SimNode node(nh, pnh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM("vsonar sim: " << e.what());
    return 1;
  }
  return 0;
}
