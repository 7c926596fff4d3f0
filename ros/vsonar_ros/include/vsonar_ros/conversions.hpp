// Conversions between ROS messages and vsonar's library types: free functions,
// no state, no algorithm (SPEC §6). Frames follow REP 103, ranges REP 117.
#pragma once

#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Twist.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>
#include <visualization_msgs/MarkerArray.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "vsonar/behavior.hpp"
#include "vsonar/config.hpp"
#include "vsonar/image.hpp"
#include "vsonar/radial_model.hpp"
#include "vsonar/result.hpp"

namespace vsonar_ros {

// The encodings the node reads (sensor_msgs/image_encodings.h names):
//   yuv422       UYVY byte order (U0 Y0 V0 Y1), what ROS calls yuv422
//   yuv422_yuy2  YUYV byte order (Y0 U0 Y1 V0), the AIBO's and most webcams'
//   rgb8, bgr8   converted to YUV once per frame (into `scratch`)
bool isSupportedEncoding(const std::string& encoding);

// A view of the image's bytes (YUV encodings: no copy) or of `scratch`, which
// holds the image converted to YUV 4:4:4 (RGB encodings; `scratch` keeps its
// capacity, so a stream of equal-sized frames allocates once). The message (and
// `scratch`) must outlive the view. Errors name the encoding, size or step at fault.
vsonar::Result<vsonar::ImageView> imageView(const sensor_msgs::Image& image,
                                            std::vector<std::uint8_t>& scratch);

// RGB of an image message in any supported encoding (for the debug overlay).
void toRgb(const vsonar::ImageView& view, std::vector<std::uint8_t>& rgb);

// An image message of an RGB buffer (r, g, b per pixel, rows without padding)
// in one of the supported encodings (the simulator's camera).
vsonar::Status fromRgb(const std::vector<std::uint8_t>& rgb, int width, int height,
                       const std::string& encoding, sensor_msgs::Image& out);

// camera_info message <-> the config's camera_info (SPEC §2.3: K, D, model).
vsonar::CameraInfo fromCameraInfoMsg(const sensor_msgs::CameraInfo& msg);
sensor_msgs::CameraInfo toCameraInfoMsg(const vsonar::CameraInfo& info);

// Checks a camera_info against its image (size) before its intrinsics are used.
vsonar::Status checkCameraInfo(const sensor_msgs::CameraInfo& info,
                               const sensor_msgs::Image& image);

// The library's camera pose (camera body frame: x along the optical axis, y
// left, z up) from tf's robot_T_optical (the image's frame_id is an optical
// frame: z forward, x right, y down, REP 103).
Eigen::Isometry3d cameraFromOptical(const Eigen::Isometry3d& robot_T_optical);

// A tf message: `parent_T_child` (the child's pose in the parent frame) at `stamp`.
geometry_msgs::TransformStamped toTransformMsg(const Eigen::Isometry3d& parent_T_child,
                                               const std::string& parent, const std::string& child,
                                               const ros::Time& stamp);

// x, y, yaw of a 3D pose (the odometry of a ground robot).
Eigen::Vector3d planarPose(const Eigen::Isometry3d& odom_T_robot);

// A LaserScan of a REP-117 scan on the model's grid: slice k at angle
// k · increment (angle_min 0, counter-clockwise, the robot frame); finite
// ranges, +inf (seen free), -inf (blocked at the near edge), NaN (no
// information) passed through unchanged. range_min/range_max bound the finite values.
void toLaserScan(const std::vector<double>& ranges, double angle_increment_rad, double range_min_m,
                 double range_max_m, sensor_msgs::LaserScan& out);

// The radial model as markers, one POINTS marker per object type (namespace
// "vsonar/<type>", id = the type's index), coloured by the type's display_rgb;
// points the model would forget at `time_s` (RadialModel::remembers) are left
// out; a type without points gets a DELETE of its marker (rviz refuses empty
// POINTS). Header left to the caller.
void toMarkers(const vsonar::RadialModel& model, const vsonar::ObjectOptions& objects,
               double time_s, visualization_msgs::MarkerArray& out);

geometry_msgs::Twist toTwist(const vsonar::WanderCommand& command);

// A ROS parameter value as a YAML scalar or flow sequence, for io::loadConfig's
// "path=VALUE" overrides. Structs (maps) are not values: an error.
vsonar::Result<std::string> yamlOfParam(const XmlRpc::XmlRpcValue& value);

}  // namespace vsonar_ros
