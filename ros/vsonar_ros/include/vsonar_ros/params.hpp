// ROS parameters → vsonar config: the nodes read the YAML the CLI uses
// (~config) and take every parameter under a config section as an override.
#pragma once

#include <ros/node_handle.h>

#include <string>
#include <vector>

#include "vsonar/result.hpp"

namespace vsonar_ros {

// ~config (a path; absent: "") and, for each parameter under ~camera, ~colors,
// ~objects, ~scan, ~model or ~behavior, an override "section.key=VALUE" (a
// struct recurses: `~behavior: {max_speed_mps: 0.1}` = behavior.max_speed_mps=0.1),
// in the form io::loadConfig takes. Errors name the parameter.
vsonar::Status readConfigParams(const ros::NodeHandle& pnh, std::string& path,
                                std::vector<std::string>& sets);

}  // namespace vsonar_ros
