// vsonar_node: the visual sonar node (see sonar_node.hpp for its topics).
#include <ros/ros.h>

#include <exception>

#include "vsonar_ros/sonar_node.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "vsonar");
  try {
    vsonar_ros::SonarNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM("vsonar: " << e.what());
    return 1;
  }
  return 0;
}
