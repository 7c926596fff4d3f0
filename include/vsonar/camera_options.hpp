// The camera section of the config (SPEC §3): camera_info as ROS writes it and
// the camera's pose on the robot. Defaults live here (config.hpp gathers the
// sections).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "vsonar/camera.hpp"
#include "vsonar/result.hpp"

namespace vsonar {

// robot_T_camera as URDF writes it (SPEC §1): the camera body frame (x along the
// optical axis, y left, z up) in base_footprint, xyz in metres and fixed-axis
// roll, pitch, yaw in radians. pitch > 0 looks down.
struct CameraPoseOptions {
  std::array<double, 3> xyz{0.0, 0.0, 0.25};
  std::array<double, 3> rpy{0.0, 0.35, 0.0};
};

// A matrix as ROS camera_info files write it: {rows, cols, data (row-major)}.
struct RosMatrix {
  int rows = 0;
  int cols = 0;
  std::vector<double> data;
};

// The keys of a ROS camera_info YAML file (camera_calibration_parsers).
// Defaults: an AIBO-like 176x144 camera with a 55 degree horizontal field of view.
struct CameraInfo {
  int image_width = 176;
  int image_height = 144;
  std::string camera_name;
  RosMatrix camera_matrix{3, 3, {169.05, 0.0, 87.5, 0.0, 169.05, 71.5, 0.0, 0.0, 1.0}};
  std::string distortion_model = "none";  // none, plumb_bob or equidistant
  RosMatrix distortion_coefficients{1, 0, {}};
  RosMatrix rectification_matrix{3, 3, {1, 0, 0, 0, 1, 0, 0, 0, 1}};  // read, not used
  RosMatrix projection_matrix{
      3, 4, {169.05, 0, 87.5, 0, 0, 169.05, 71.5, 0, 0, 0, 1, 0}};  // read, not used
};

// Intrinsics from camera_info: K and D of the raw (distorted) image. Names the
// key that is wrong (e.g. "camera.camera_info.distortion_coefficients: plumb_bob
// needs 5 coefficients, got 4").
Result<CameraIntrinsics> toIntrinsics(const CameraInfo& info);

// The camera_info of `intrinsics` (the inverse of toIntrinsics; projection
// matrix [K | 0], identity rectification).
CameraInfo toCameraInfo(const CameraIntrinsics& intrinsics);

struct CameraOptions {
  CameraInfo camera_info;
  CameraPoseOptions pose;
};

}  // namespace vsonar
