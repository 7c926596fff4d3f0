// The nodes as nodelets: vsonar_ros/SonarNodelet and vsonar_ros/SimNodelet
// (nodelet_plugins.xml), the same classes as the executables. In one nodelet
// manager with a camera driver, images reach the sonar without a copy.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "vsonar_ros/sim_node.hpp"
#include "vsonar_ros/sonar_node.hpp"

namespace vsonar_ros {

template <typename Node>
class NodeletOf : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      node_ = std::make_unique<Node>(getNodeHandle(), getPrivateNodeHandle());
    } catch (const std::exception& e) {
      NODELET_FATAL_STREAM(getName() << ": " << e.what());
      throw;
    }
  }
  std::unique_ptr<Node> node_;
};

class SonarNodelet : public NodeletOf<SonarNode> {};
class SimNodelet : public NodeletOf<SimNode> {};

}  // namespace vsonar_ros

PLUGINLIB_EXPORT_CLASS(vsonar_ros::SonarNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(vsonar_ros::SimNodelet, nodelet::Nodelet)
