// sim_node: the vsonar simulator's robot under ROS (see sim_node.hpp for its topics).
#include <ros/ros.h>

#include <exception>

#include "vsonar_ros/sim_node.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "vsonar_sim");
  try {
    vsonar_ros::SimNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM("vsonar sim: " << e.what());
    return 1;
  }
  return 0;
}
