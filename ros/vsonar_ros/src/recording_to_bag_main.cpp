// recording_to_bag: a ROS 1 bag of a `vsonar sim --record` recording, as a
// robot would have recorded it (`rosbag record`):
//
//   /camera/image_raw             sensor_msgs/Image, yuv422_yuy2 (or with
//   /camera/image_raw/compressed  --compressed: sensor_msgs/CompressedImage, JPEG)
//   /camera/camera_info           the recording's config's camera_info
//   /tf                           odom -> base_footprint at each odometry sample,
//                                 base_footprint -> camera_optical_frame at each frame
//
// Frame k is stamped START + k / fps (the stamps `vsonar run` gives the
// recording's frames folder), the odometry and poses START + their t. Made for
// the bag reader's test, and for trying `vsonar run --input X.bag` without a robot.
#include <rosbag/bag.h>
#include <sensor_msgs/CompressedImage.h>
#include <tf2_msgs/TFMessage.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "vsonar/camera.hpp"
#include "vsonar/io/config_io.hpp"
#include "vsonar/io/image_io.hpp"
#include "vsonar/io/stream_io.hpp"
#include "vsonar/io/vision_io.hpp"
#include "vsonar/sim/arena.hpp"
#include "vsonar_ros/conversions.hpp"

namespace {

constexpr const char* kUsage =
    "usage: recording_to_bag RECORDING OUT.bag [--compressed] [--fps F] [--start S]\n"
    "  RECORDING     a folder written by vsonar sim --record (frames/, poses.jsonl,\n"
    "                odometry.csv, config.yaml)\n"
    "  --compressed  JPEG images on /camera/image_raw/compressed (default: raw YUYV\n"
    "                on /camera/image_raw)\n"
    "  --fps F       the recording's frame rate (default 25)\n"
    "  --start S     the stamp of the first frame, in s (default 1000)\n";

template <typename T>
T orDie(vsonar::Result<T> r) {
  if (!r) {
    std::cerr << "recording_to_bag: " << r.error() << "\n";
    std::exit(1);
  }
  return std::move(r).value();
}

tf2_msgs::TFMessage tfOf(const Eigen::Isometry3d& parent_T_child, const std::string& parent,
                         const std::string& child, const ros::Time& stamp) {
  tf2_msgs::TFMessage m;
  m.transforms.push_back(vsonar_ros::toTransformMsg(parent_T_child, parent, child, stamp));
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  std::string rec, out;
  bool compressed = false;
  double fps = 25.0, start = 1000.0;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--compressed") {
      compressed = true;
    } else if ((args[i] == "--fps" || args[i] == "--start") && i + 1 < args.size()) {
      (args[i] == "--fps" ? fps : start) = std::atof(args[++i].c_str());
    } else if (args[i] == "-h" || args[i] == "--help") {
      std::cout << kUsage;
      return 0;
    } else if (rec.empty()) {
      rec = args[i];
    } else if (out.empty()) {
      out = args[i];
    } else {
      std::cerr << kUsage;
      return 2;
    }
  }
  if (rec.empty() || out.empty() || !(fps > 0) || !(start > 0)) {
    std::cerr << kUsage;
    return 2;
  }
  const vsonar::Config config = orDie(vsonar::io::loadConfig(rec + "/config.yaml", {})).config;
  const std::vector<std::string> frames = orDie(vsonar::io::listImageFiles(rec + "/frames"));
  const std::vector<vsonar::io::PoseSample> poses =
      orDie(vsonar::io::readPosesJsonl(rec + "/poses.jsonl"));
  const std::vector<vsonar::io::OdometrySample> odometry =
      orDie(vsonar::io::readOdometryCsv(rec + "/odometry.csv"));
  const vsonar::CameraInfo& camera = config.camera.camera_info;
  const vsonar::io::ImageSize size{camera.image_width, camera.image_height};

  rosbag::Bag bag;
  try {
    bag.open(out, rosbag::bagmode::Write);
    const ros::Time t0(start);
    for (const vsonar::io::OdometrySample& s : odometry) {
      const ros::Time stamp = t0 + ros::Duration(s.t);
      bag.write("/tf", stamp,
                tfOf(vsonar::sim::worldTRobot(vsonar::sim::makePose(s.x, s.y, s.theta)), "odom",
                     "base_footprint", stamp));
    }
    for (const vsonar::io::PoseSample& p : poses) {
      const ros::Time stamp = t0 + ros::Duration(p.t);
      bag.write("/tf", stamp,
                tfOf(vsonar::robotTOptical(p.robot_T_camera), "base_footprint",
                     "camera_optical_frame", stamp));
    }
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const ros::Time stamp = t0 + ros::Duration(static_cast<double>(k) / fps);
      vsonar::Result<vsonar::io::YuvImage> read =
          vsonar::io::readImage(frames[k], vsonar::io::ImageFileFormat::kYuyv, size);
      if (!read) throw std::runtime_error(read.error());
      const vsonar::io::YuvImage& yuyv = *read;
      std_msgs::Header header;
      header.seq = static_cast<std::uint32_t>(k);
      header.stamp = stamp;
      header.frame_id = "camera_optical_frame";
      sensor_msgs::CameraInfo info = vsonar_ros::toCameraInfoMsg(camera);
      info.header = header;
      bag.write("/camera/camera_info", stamp, info);
      if (compressed) {
        vsonar::io::RgbImage rgb = vsonar::io::toRgb(yuyv);
        cv::Mat bgr;
        cv::cvtColor(cv::Mat(rgb.height, rgb.width, CV_8UC3, rgb.rgb.data()), bgr,
                     cv::COLOR_RGB2BGR);
        sensor_msgs::CompressedImage image;
        image.header = header;
        image.format = "rgb8; jpeg compressed bgr8";
        cv::imencode(".jpg", bgr, image.data, {cv::IMWRITE_JPEG_QUALITY, 95});
        bag.write("/camera/image_raw/compressed", stamp, image);
      } else {
        sensor_msgs::Image image;
        image.header = header;
        image.encoding = "yuv422_yuy2";
        image.width = static_cast<std::uint32_t>(yuyv.width());
        image.height = static_cast<std::uint32_t>(yuyv.height());
        image.step = image.width * 2;
        image.data = yuyv.bytes();
        bag.write("/camera/image_raw", stamp, image);
      }
    }
    bag.close();
  } catch (const std::exception& e) {  // rosbag's, ros::Time's range (--start)
    std::cerr << "recording_to_bag: " << out << ": " << e.what() << "\n";
    std::error_code ec;
    std::filesystem::remove(out, ec);  // no half-written bag left behind
    return 1;
  }
  std::cout << "wrote " << out << " (" << frames.size() << " frames, " << odometry.size()
            << " odometry samples)\n";
  return 0;
}
