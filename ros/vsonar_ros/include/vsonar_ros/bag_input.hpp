// ROS 1 bags as `vsonar run --input FILE.bag` (issue 16): the frames of one
// image topic, the camera_info beside it, the camera's pose and the odometry
// from the bag's tf, read with rosbag_storage (no ROS master, no roscore).
//
//   frames      sensor_msgs/Image (yuv422, yuv422_yuy2, rgb8, bgr8) or
//               sensor_msgs/CompressedImage (JPEG, PNG), in the bag's order
//   t           the header stamp less the first frame's (s): the first frame
//               is at 0, as a video's; the absolute stamp is in the frame's name
//   camera_info the first message on the camera_info topic (default: the image
//               topic's sibling, /camera/image_raw -> /camera/camera_info);
//               none in the bag: the config's
//   camera pose tf base_frame <- the image's frame_id (an optical frame, REP
//               103) at the frame's stamp; no such transform anywhere in the
//               bag: the config's camera.pose
//   odometry    tf odom_frame <- base_frame (x, y, yaw) at the stamp of each
//               moving transform on that chain (what the odometry published,
//               e.g. odom -> base_footprint at 50 Hz), t as the frames'; none in
//               the bag: the robot stands still
//
// All of /tf and /tf_static is read when the bag is opened (tf2::BufferCore
// keeping the whole bag), the images one at a time as the stream goes on.
// The interface has no ROS types: the command includes it without ROS headers.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vsonar/config.hpp"
#include "vsonar/io/stream_io.hpp"
#include "vsonar/result.hpp"

namespace vsonar_ros {

struct BagOptions {
  std::string image_topic;        // empty: the bag's one image topic
  std::string camera_info_topic;  // empty: the image topic's sibling camera_info
  bool use_camera_info = true;    // false: the config's camera_info, whatever the bag holds
  std::string base_frame = "base_footprint";
  std::string odom_frame = "odom";  // empty: no odometry
};

// What the bag's tf says about the frame last read.
struct BagFramePose {
  std::optional<Eigen::Isometry3d> robot_T_camera;  // the camera body frame in base_frame
  std::string no_camera_pose;                       // why not, when not
};

// True when `path` is a ROS 1 bag: its first bytes are "#ROSBAG V2.0" (also
// a bag that is being recorded, X.bag.active).
bool looksLikeBag(const std::string& path);

class BagSource : public vsonar::io::FrameSource {
 public:
  // Errors name the bag and what is wrong: not a bag, not indexed (a
  // recording cut off: `rosbag reindex`), no such image topic (the image
  // topics it has are listed), a camera_info that does not fit the images.
  static vsonar::Result<std::unique_ptr<BagSource>> open(const std::string& path,
                                                         const BagOptions& options);
  ~BagSource() override;

  vsonar::io::FrameRead next(vsonar::io::Frame& frame, std::string& message) override;
  int frameCount() const override;
  bool live() const override { return false; }
  std::string description() const override;

  // The bag's camera_info, if the topic has one.
  const std::optional<vsonar::CameraInfo>& cameraInfo() const;
  // What open() decided, for people: the topics used, what was not in the bag.
  const std::vector<std::string>& notes() const;
  // The bag has tf from base_frame to the camera / from odom_frame to base_frame.
  bool hasCameraTf() const;
  bool hasOdometryTf() const;
  // The camera pose at the stamp of the frame next() read last (when hasCameraTf()).
  const BagFramePose& pose() const;
  // The odometry samples (line: 1-based sample number, for messages), t as the frames'.
  const std::vector<vsonar::io::OdometrySample>& odometry() const;
  // How the odometry is named in messages: "X.bag tf odom <- base_footprint".
  std::string odometryName() const;

 private:
  struct State;
  explicit BagSource(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace vsonar_ros
