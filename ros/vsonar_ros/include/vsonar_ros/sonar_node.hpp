// The vsonar node: camera image and tf → the library's sonar loop
// (VisualSonar: pipeline, odometry, radial model, wander) → REP-117 LaserScan,
// markers, debug overlay and (optionally) cmd_vel. One class for both the node
// executable and the nodelet.
//
// Topics (relative to the node handle `nh`, private ones to `pnh`):
//   in   image, camera_info   image_transport camera (yuv422, yuv422_yuy2, rgb8, bgr8)
//   in   tf                   base_frame ← image frame (the camera's optical frame) and
//                             odom_frame ← base_frame, both at the image's stamp
//   out  scan                 sensor_msgs/LaserScan of the avoid set, frame base_frame
//   out  scan/<type>          one per name in ~type_scans
//   out  ~markers             visualization_msgs/MarkerArray of the radial model
//   out  ~debug_image         the Figure-1 overlay (rgb8), only drawn when subscribed
//   out  cmd_vel              geometry_msgs/Twist from wander, when ~publish_cmd_vel
//
// Lazy: the image is subscribed only while something subscribes to an output
// (always with ~publish_cmd_vel). Bad input (an unsupported encoding, a
// camera_info of another size, a missing or late tf, stamps out of order, a
// jump of the odometry) skips the message with a throttled warning. Time that
// jumps back (images or tf far before what came last) starts the model and the
// tf buffer afresh, so one message from the future cannot blind the node.
#pragma once

#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "vsonar/color_table.hpp"
#include "vsonar/config.hpp"
#include "vsonar/sonar.hpp"

namespace vsonar_ros {

struct SonarNodeOptions {
  std::string config_path;               // ~config: the YAML the CLI reads ("" = defaults)
  std::vector<std::string> config_sets;  // ROS parameter overrides as "path=VALUE"
  std::string base_frame = "base_footprint";
  std::string odom_frame = "odom";  // "" = no odometry: the robot stands still
  double tf_timeout_s = 0.1;        // how long an image waits for its transforms
  bool publish_cmd_vel = false;
  double cmd_vel_timeout_s = 0.5;  // no frame for this long: a zero cmd_vel, once
  double max_frame_gap_s = 0.5;    // a longer gap between images warns of dropped frames
  double max_time_jump_s = 5.0;    // an image this much before the previous: time restarted
  std::vector<std::string> type_scans;
  double warn_period_s = 5.0;  // throttling of each kind of warning
};

// Reads the options from the private node handle: ~config, the node's own
// parameters, and every parameter under a config section (~camera/…,
// ~colors/…, ~objects/…, ~scan/…, ~model/…, ~behavior/…) as an override of
// the YAML (`~behavior/max_speed_mps: 0.1` = `--set behavior.max_speed_mps=0.1`).
vsonar::Result<SonarNodeOptions> readSonarOptions(const ros::NodeHandle& pnh);

class SonarNode {
 public:
  // Throws std::runtime_error with one line when the config or options are wrong.
  SonarNode(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  void onImage(const sensor_msgs::ImageConstPtr& image,
               const sensor_msgs::CameraInfoConstPtr& info);
  void updateSubscription();
  bool wanted() const;
  bool ensureSonar(const sensor_msgs::CameraInfo& info, std::string& error);
  bool ensureTable(std::string& error);
  // The transform at `stamp`, waiting up to ~tf_timeout_s; on failure `error`
  // says why, and `tf_cleared` is set when tf was so far ahead of the stamp
  // that the buffer had to be cleared.
  std::optional<Eigen::Isometry3d> lookup(const std::string& target, const std::string& source,
                                          const ros::Time& stamp, std::string& error,
                                          bool& tf_cleared);
  void warn(const std::string& kind, const std::string& text);
  void reportWarnings();  // the sonar's, throttled per kind
  void publish(const std_msgs::Header& header, const vsonar::ImageView& view,
               const std::string& camera_frame);
  void onWatchdog(const ros::TimerEvent&);

  ros::NodeHandle nh_, pnh_;
  SonarNodeOptions options_;
  vsonar::Config config_;
  std::optional<vsonar::ColorTable> table_;
  // The loop (vision, odometry, model, behaviour), made at the first image
  // (its camera_info gives the camera).
  std::optional<vsonar::VisualSonar> sonar_;
  vsonar::SonarOptions sonar_options_;
  sensor_msgs::CameraInfo sonar_info_;  // the camera_info the sonar's pipeline was made from
  std::uint32_t avoid_mask_ = 0;
  std::vector<std::uint32_t> type_masks_;

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  image_transport::ImageTransport it_;
  image_transport::CameraSubscriber camera_sub_;
  ros::Publisher scan_pub_, markers_pub_, cmd_pub_;
  std::vector<ros::Publisher> type_pubs_;
  image_transport::Publisher debug_pub_;
  ros::Timer watchdog_;
  std::mutex mutex_;               // the model and what feeds it: images, the watchdog
  std::mutex subscription_mutex_;  // camera_sub_, from the connect callbacks

  struct Throttle {
    ros::WallTime last;
    int suppressed = 0;
  };
  std::map<std::string, Throttle> throttles_;  // per kind of warning

  bool resubscribed_ = false;
  // The stamp of an image that jumped back in time, waiting for a second one
  // after it to confirm the jump (NaN: none).
  double jump_candidate_s_ = std::numeric_limits<double>::quiet_NaN();
  ros::Time last_frame_time_;  // ROS time of the last usable image (the watchdog)
  bool moving_ = false;        // the last cmd_vel was not zero
  std::vector<std::uint8_t> scratch_;
  std::vector<double> ranges_;
  sensor_msgs::LaserScan scan_msg_;
  visualization_msgs::MarkerArray markers_msg_;
};

}  // namespace vsonar_ros
