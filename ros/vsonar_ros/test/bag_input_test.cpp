// ROS 1 bags as `vsonar run --input FILE.bag` (issue 16): the reader on bags
// written here with rosbag::Bag, and the command on a bag of a simulator
// recording, which must replay as the simulator's own loop answered. No
// roscore: bags are files.
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../../../tests/cli_runner.hpp"
#include "vsonar/camera.hpp"
#include "vsonar/io/config_io.hpp"
#include "vsonar/sim/arena.hpp"
#include "vsonar_ros/bag_input.hpp"
#include "vsonar_ros/conversions.hpp"

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using vsonar::io::Frame;
using vsonar::io::FrameRead;
using vsonar::testing::CommandRun;
using vsonar::testing::ScratchDir;
using vsonar::testing::vsonar;
using vsonar_ros::BagOptions;
using vsonar_ros::BagSource;

const vsonar::Config& presetConfig() {
  static const vsonar::Config config =
      vsonar::io::loadConfig(vsonar::testing::sourceDir() + "/config/robocup_aibo.yaml", {})
          .value()
          .config;
  return config;
}

sensor_msgs::Image greyImage(const ros::Time& stamp, int width, int height,
                             const std::string& encoding = "yuv422_yuy2") {
  sensor_msgs::Image image;
  image.header.stamp = stamp;
  image.header.frame_id = "camera_optical_frame";
  image.encoding = encoding;
  image.width = static_cast<std::uint32_t>(width);
  image.height = static_cast<std::uint32_t>(height);
  image.step = image.width * 2;
  image.data.assign(static_cast<std::size_t>(image.step) * image.height, 128);
  return image;
}

tf2_msgs::TFMessage tf(const Eigen::Isometry3d& parent_T_child, const std::string& parent,
                       const std::string& child, const ros::Time& stamp) {
  tf2_msgs::TFMessage m;
  m.transforms.push_back(vsonar_ros::toTransformMsg(parent_T_child, parent, child, stamp));
  return m;
}

std::unique_ptr<BagSource> openOrFail(const std::string& path, const BagOptions& options = {}) {
  vsonar::Result<std::unique_ptr<BagSource>> bag = BagSource::open(path, options);
  EXPECT_TRUE(bag.ok()) << bag.error();
  return bag.ok() ? std::move(bag).value() : nullptr;
}

std::string notes(const BagSource& bag) {
  std::string all;
  for (const std::string& n : bag.notes()) all += n + "\n";
  return all;
}

// ---- the reader -------------------------------------------------------------------

TEST(BagSource, TimeStartsAtTheFirstFrameAndTheAbsoluteStampIsInTheName) {
  ScratchDir dir;
  const std::string path = dir / "b.bag";
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    for (int k = 0; k < 3; ++k) {
      const ros::Time stamp(500.0 + 0.1 * k);
      bag.write("/cam/image_raw", stamp, greyImage(stamp, 8, 4));
    }
    // Not tf's message type on /tf: said, not read.
    geometry_msgs::TransformStamped t;
    t.header.stamp = ros::Time(500.0);
    bag.write("/tf", t.header.stamp, t);
  }
  std::unique_ptr<BagSource> bag = openOrFail(path);
  ASSERT_TRUE(bag);
  EXPECT_EQ(bag->frameCount(), 3);
  EXPECT_FALSE(bag->live());
  EXPECT_FALSE(bag->hasCameraTf());
  EXPECT_FALSE(bag->hasOdometryTf());
  EXPECT_FALSE(bag->cameraInfo());
  // What was not in the bag is said, with what stands in for it.
  EXPECT_NE(notes(*bag).find("no /cam/camera_info: the config's camera_info"), std::string::npos)
      << notes(*bag);
  EXPECT_NE(notes(*bag).find("the config's camera.pose"), std::string::npos) << notes(*bag);
  EXPECT_NE(notes(*bag).find("the robot stands still"), std::string::npos) << notes(*bag);
  EXPECT_NE(notes(*bag).find("/tf holds geometry_msgs/TransformStamped, not tf2_msgs/TFMessage: "
                             "not read"),
            std::string::npos)
      << notes(*bag);
  Frame frame;
  std::string message;
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(bag->next(frame, message), FrameRead::kFrame) << message;
    EXPECT_EQ(frame.index, k);
    EXPECT_NEAR(frame.t, 0.1 * k, 1e-9);
    EXPECT_EQ(frame.image.width(), 8);
    EXPECT_EQ(frame.image.height(), 4);
    EXPECT_EQ(frame.image.format(), vsonar::PixelFormat::kYuyv);
    EXPECT_NE(frame.name.find("stamp 50" + std::to_string(k / 10) + "."), std::string::npos)
        << frame.name;
  }
  EXPECT_EQ(frame.name, "frame 2 (stamp 500.200000000)");
  EXPECT_EQ(bag->next(frame, message), FrameRead::kEnd);
}

TEST(BagSource, AnImageTopicIsChosenOrTheBagsImageTopicsAreListed) {
  ScratchDir dir;
  const std::string path = dir / "two.bag";
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    const ros::Time stamp(10.0);
    bag.write("/left/image_raw", stamp, greyImage(stamp, 8, 4));
    bag.write("/right/image_raw", stamp, greyImage(stamp, 8, 4));
    bag.write("/tf", stamp, tf(Eigen::Isometry3d::Identity(), "odom", "base_footprint", stamp));
  }
  vsonar::Result<std::unique_ptr<BagSource>> none = BagSource::open(path, {});
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error(), path +
                              ": --image-topic is needed (the bag's image topics: "
                              "/left/image_raw, /right/image_raw)");
  BagOptions options;
  options.image_topic = "/nope";
  vsonar::Result<std::unique_ptr<BagSource>> missing = BagSource::open(path, options);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error(), path + ": no topic /nope (the bag's image topics: /left/image_raw, "
                                    "/right/image_raw)");
  options.image_topic = "/tf";
  vsonar::Result<std::unique_ptr<BagSource>> not_images = BagSource::open(path, options);
  ASSERT_FALSE(not_images.ok());
  EXPECT_NE(not_images.error().find("/tf holds tf2_msgs/TFMessage, not sensor_msgs/Image"),
            std::string::npos)
      << not_images.error();
  options.image_topic = "/right/image_raw";
  std::unique_ptr<BagSource> right = openOrFail(path, options);
  ASSERT_TRUE(right);
  EXPECT_EQ(right->frameCount(), 1);
  EXPECT_EQ(right->description(), "bag " + path + " (/right/image_raw)");
}

// The camera pose from tf base <- the image's frame_id (an optical frame), the
// odometry at the stamps where its chain moved: here odom -> base_link at
// 50 Hz and a static base_link -> base_footprint, as many robots publish.
TEST(BagSource, CameraPoseAndOdometryComeFromTheBagsTf) {
  ScratchDir dir;
  const std::string path = dir / "tf.bag";
  const Eigen::Isometry3d link_T_footprint(Eigen::Translation3d(-0.1, 0.0, 0.0));
  Eigen::Isometry3d robot_T_camera = Eigen::Isometry3d::Identity();
  robot_T_camera.translate(Eigen::Vector3d(0.05, 0.0, 0.2));
  robot_T_camera.rotate(Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitY()));
  const ros::Time start(100.0);
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    bag.write("/tf_static", start, tf(link_T_footprint, "base_link", "base_footprint", start));
    bag.write("/tf_static", start,
              tf(vsonar::robotTOptical(robot_T_camera), "base_footprint", "camera_optical_frame",
                 start));
    for (int k = 0; k <= 50; ++k) {  // 1 s at 50 Hz: driving along x, turning
      const ros::Time stamp = start + ros::Duration(0.02 * k);
      bag.write("/tf", stamp,
                tf(vsonar::sim::worldTRobot(vsonar::sim::makePose(0.01 * k, 0.0, 0.004 * k)),
                   "odom", "base_link", stamp));
    }
    for (int k = 0; k < 25; ++k) {
      const ros::Time stamp = start + ros::Duration(0.04 * k);
      bag.write("/camera/image_raw", stamp, greyImage(stamp, 8, 4));
    }
    // One transform stamped far ahead (a clock that jumped), recorded midway:
    // it must not push the others out of tf's buffer.
    const ros::Time future = start + ros::Duration(100000.0);
    bag.write("/tf", start + ros::Duration(0.5),
              tf(vsonar::sim::worldTRobot(vsonar::sim::makePose(9.0, 9.0, 0.0)), "odom",
                 "base_link", future));
    // Links the sonar does not need are not kept (nor counted).
    for (int k = 0; k <= 50; ++k) {
      const ros::Time stamp = start + ros::Duration(0.02 * k);
      bag.write("/tf", stamp, tf(Eigen::Isometry3d::Identity(), "base_link", "wheel", stamp));
    }
    // A static map -> odom: above the odometry's chain, not on it.
    bag.write("/tf_static", start, tf(Eigen::Isometry3d::Identity(), "map", "odom", start));
  }
  std::unique_ptr<BagSource> bag = openOrFail(path);
  ASSERT_TRUE(bag);
  EXPECT_TRUE(bag->hasCameraTf()) << notes(*bag);
  EXPECT_TRUE(bag->hasOdometryTf()) << notes(*bag);
  EXPECT_NE(notes(*bag).find("54 transforms of tf"), std::string::npos)
      << "the 2 static ones, 51 + 1 of the odometry; not the wheel's nor map's: " << notes(*bag);
  ASSERT_EQ(bag->odometry().size(), 52u) << notes(*bag);
  EXPECT_NEAR(bag->odometry().back().t, 100000.0, 1e-6);
  for (std::size_t k = 0; k + 1 < bag->odometry().size(); ++k) {
    const vsonar::io::OdometrySample& s = bag->odometry()[k];
    EXPECT_EQ(s.line, static_cast<int>(k) + 1);
    EXPECT_NEAR(s.t, 0.02 * k, 1e-9);
    // base_footprint in odom: base_link's pose, then 0.1 m back along its heading.
    const double theta = 0.004 * k;
    EXPECT_NEAR(s.x, 0.01 * k - 0.1 * std::cos(theta), 1e-9);
    EXPECT_NEAR(s.y, -0.1 * std::sin(theta), 1e-9);
    EXPECT_NEAR(s.theta, theta, 1e-9);
  }
  EXPECT_EQ(bag->odometryName(), "tf.bag tf odom <- base_footprint");
  Frame frame;
  std::string message;
  ASSERT_EQ(bag->next(frame, message), FrameRead::kFrame) << message;
  ASSERT_TRUE(bag->pose().robot_T_camera) << bag->pose().no_camera_pose;
  EXPECT_TRUE(bag->pose().robot_T_camera->isApprox(robot_T_camera, 1e-9));

  // Without the odometry's frame in the bag, or asked not to: no odometry.
  BagOptions options;
  options.odom_frame = "world";
  std::unique_ptr<BagSource> no_map = openOrFail(path, options);
  ASSERT_TRUE(no_map);
  EXPECT_FALSE(no_map->hasOdometryTf());
  EXPECT_TRUE(no_map->odometry().empty());
  EXPECT_NE(notes(*no_map).find("no moving tf world <- base_footprint in the bag: the robot stands "
                                "still"),
            std::string::npos)
      << notes(*no_map);
}

// tf1's frame names ("/odom") are tf2's without the slash; a camera_info of an
// uncalibrated camera (K all 0) is the config's; stamps more than 2^31 s apart
// (ros::Duration's range) are still frames.
TEST(BagSource, Tf1NamesUncalibratedCamerasAndFarStampsAreRead) {
  ScratchDir dir;
  const std::string path = dir / "tf1.bag";
  const ros::Time start(100.0);
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    for (int k = 0; k < 3; ++k) {
      const ros::Time stamp = start + ros::Duration(0.04 * k);
      tf2_msgs::TFMessage m =
          tf(vsonar::sim::worldTRobot(vsonar::sim::makePose(0.1 * k, 0.0, 0.0)), "/odom",
             "/base_footprint", stamp);
      m.transforms.push_back(vsonar_ros::toTransformMsg(
          Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.2)), "/base_footprint",
          "/camera_optical_frame", stamp));
      bag.write("/tf", stamp, m);
      sensor_msgs::Image image = greyImage(stamp, 8, 4);
      image.header.frame_id = "/camera_optical_frame";
      bag.write("/camera/image_raw", stamp, image);
      sensor_msgs::CameraInfo info;  // all zeros: what a driver without a calibration sends
      info.header = image.header;
      info.width = 8;
      info.height = 4;
      bag.write("/camera/camera_info", stamp, info);
    }
    const ros::Time far(4000000000.0);
    bag.write("/camera/image_raw", start + ros::Duration(1.0), greyImage(far, 8, 4));
    bag.write("/camera/image_raw", start + ros::Duration(2.0), greyImage(ros::Time(1.0), 8, 4));
  }
  std::unique_ptr<BagSource> bag = openOrFail(path);
  ASSERT_TRUE(bag);
  EXPECT_TRUE(bag->hasCameraTf()) << notes(*bag);
  EXPECT_TRUE(bag->hasOdometryTf()) << notes(*bag);
  EXPECT_EQ(bag->odometry().size(), 3u) << notes(*bag);
  EXPECT_FALSE(bag->cameraInfo());
  EXPECT_NE(notes(*bag).find("/camera/camera_info is not calibrated (K all 0): the config's "
                             "camera_info"),
            std::string::npos)
      << notes(*bag);
  Frame frame;
  std::string message;
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(bag->next(frame, message), FrameRead::kFrame) << message;
    ASSERT_TRUE(bag->pose().robot_T_camera) << bag->pose().no_camera_pose;
  }
  ASSERT_EQ(bag->next(frame, message), FrameRead::kFrame) << message;
  EXPECT_NEAR(frame.t, 4000000000.0 - 100.0, 1e-3);
  ASSERT_EQ(bag->next(frame, message), FrameRead::kFrame) << message;
  EXPECT_NEAR(frame.t, -99.0, 1e-6) << "time went back: the sonar says so, not the reader";
  EXPECT_EQ(bag->next(frame, message), FrameRead::kEnd);
}

// A bag damaged in its middle (a disk error): the messages there are bad
// frames, and the stream goes on after them.
TEST(BagSource, MessagesDamagedInTheMiddleAreBadFramesAndTheRestIsRead) {
  ScratchDir dir;
  const std::string path = dir / "damaged.bag";
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    for (int k = 0; k < 60; ++k) {
      const ros::Time stamp(100.0 + 0.04 * k);
      bag.write("/camera/image_raw", stamp, greyImage(stamp, 64, 48));
    }
  }
  std::string bytes = vsonar::testing::slurp(path);
  // Frames are ~6.3 KB: 20 KB of garbage from 40 % of the file hits about 4.
  const std::size_t from = bytes.size() * 2 / 5;
  for (std::size_t i = from; i < from + 20000; ++i) bytes[i] = static_cast<char>(0xA5);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  std::unique_ptr<BagSource> bag = openOrFail(path);
  ASSERT_TRUE(bag);
  Frame frame;
  std::string message;
  int good = 0, bad = 0, good_after_bad = 0;
  for (FrameRead r; (r = bag->next(frame, message)) != FrameRead::kEnd;) {
    if (r == FrameRead::kFrame) {
      ++good;
      good_after_bad += bad > 0;
    } else {
      ++bad;
      EXPECT_EQ(r, FrameRead::kBadFrame);
      EXPECT_FALSE(message.empty());
    }
  }
  EXPECT_EQ(good + bad, 60);
  EXPECT_GE(bad, 1);
  EXPECT_GT(good_after_bad, 20) << "the frames after the damage are read";
}

// A camera pose that tf cannot give at a frame's stamp (before the camera's
// first transform) is said per frame; the frames after it have theirs.
TEST(BagSource, AFrameBeforeItsTransformHasNoCameraPoseAndSaysWhy) {
  ScratchDir dir;
  const std::string path = dir / "late_tf.bag";
  const ros::Time start(100.0);
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    for (int k = 0; k < 4; ++k) {
      const ros::Time stamp = start + ros::Duration(0.04 * k);
      bag.write("/camera/image_raw", stamp, greyImage(stamp, 8, 4));
      if (k >= 1) {
        bag.write("/tf", stamp,
                  tf(Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.2)), "base_footprint",
                     "camera_optical_frame", stamp));
      }
    }
  }
  std::unique_ptr<BagSource> bag = openOrFail(path);
  ASSERT_TRUE(bag);
  ASSERT_TRUE(bag->hasCameraTf());
  Frame frame;
  std::string message;
  ASSERT_EQ(bag->next(frame, message), FrameRead::kFrame);
  EXPECT_FALSE(bag->pose().robot_T_camera);
  EXPECT_NE(bag->pose().no_camera_pose.find(
                "no tf base_footprint <- camera_optical_frame at 100.000000000"),
            std::string::npos)
      << bag->pose().no_camera_pose;
  ASSERT_EQ(bag->next(frame, message), FrameRead::kFrame);
  EXPECT_TRUE(bag->pose().robot_T_camera) << bag->pose().no_camera_pose;
}

// Frames vision cannot read are bad frames with the reason, and the stream
// goes on: an encoding vsonar does not read, a size the camera_info does not
// have, a JPEG that does not decode. A frame without a stamp goes at the time
// the bag recorded it. Compressed frames decode.
TEST(BagSource, BadFramesSayWhyAndTheStreamGoesOn) {
  ScratchDir dir;
  const std::string path = dir / "bad.bag";
  const vsonar::CameraInfo& camera = presetConfig().camera.camera_info;
  const int w = camera.image_width, h = camera.image_height;
  const ros::Time start(100.0);
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    sensor_msgs::CameraInfo info = vsonar_ros::toCameraInfoMsg(camera);
    info.header.stamp = start;
    bag.write("/camera/camera_info", start, info);
    bag.write("/camera/image_raw", start, greyImage(start, w, h));
    const ros::Time t1 = start + ros::Duration(0.04);
    bag.write("/camera/image_raw", t1, greyImage(t1, w, h, "mono16"));
    const ros::Time t2 = start + ros::Duration(0.08);
    bag.write("/camera/image_raw", t2, greyImage(t2, w / 2, h));
    const ros::Time t3 = start + ros::Duration(0.12);
    bag.write("/camera/image_raw", t3, greyImage(ros::Time(0), w, h));  // no stamp
  }
  std::unique_ptr<BagSource> bag = openOrFail(path);
  ASSERT_TRUE(bag);
  ASSERT_TRUE(bag->cameraInfo());
  EXPECT_EQ(bag->cameraInfo()->image_width, w);
  Frame frame;
  std::string message;
  ASSERT_EQ(bag->next(frame, message), FrameRead::kFrame) << message;
  ASSERT_EQ(bag->next(frame, message), FrameRead::kBadFrame);
  EXPECT_NE(message.find("unsupported encoding 'mono16'"), std::string::npos) << message;
  EXPECT_NEAR(frame.t, 0.04, 1e-9);
  ASSERT_EQ(bag->next(frame, message), FrameRead::kBadFrame);
  EXPECT_EQ(message, "the image is " + std::to_string(w / 2) + "x" + std::to_string(h) +
                         " but the camera_info " + std::to_string(w) + "x" + std::to_string(h));
  ASSERT_EQ(bag->next(frame, message), FrameRead::kFrame) << message;
  EXPECT_NEAR(frame.t, 0.12, 1e-9) << "a frame without a stamp at the time it was recorded";
  EXPECT_EQ(bag->next(frame, message), FrameRead::kEnd);

  // A compressed stream: JPEG and PNG decode, bytes that are neither do not.
  const std::string compressed = dir / "compressed.bag";
  {
    rosbag::Bag out(compressed, rosbag::bagmode::Write);
    const vsonar::io::RgbImage rgb{4, 2, std::vector<std::uint8_t>(4 * 2 * 3, 200)};
    ASSERT_TRUE(vsonar::io::writePng(dir / "f.png", rgb).ok());
    const std::string png = vsonar::testing::slurp(dir / "f.png");
    sensor_msgs::CompressedImage image;
    image.header.stamp = start;
    image.format = "png";
    image.data.assign(png.begin(), png.end());
    out.write("/camera/image_raw/compressed", start, image);
    image.header.stamp = start + ros::Duration(0.04);
    image.format = "rgb8; jpeg compressed bgr8";
    image.data.assign(100, 7);  // not a JPEG, recorded 0.5 s late
    out.write("/camera/image_raw/compressed", start + ros::Duration(0.54), image);
  }
  std::unique_ptr<BagSource> c = openOrFail(compressed);
  ASSERT_TRUE(c);
  ASSERT_EQ(c->next(frame, message), FrameRead::kFrame) << message;
  EXPECT_EQ(frame.image.width(), 4);
  EXPECT_EQ(frame.image.format(), vsonar::PixelFormat::kYuv444);
  EXPECT_NEAR(frame.image.bytes()[0], 200, 1) << "Y of a grey 200";
  ASSERT_EQ(c->next(frame, message), FrameRead::kBadFrame);
  EXPECT_FALSE(message.empty());
  EXPECT_NEAR(frame.t, 0.04, 1e-9) << "its header's stamp, not the time it was recorded";
  EXPECT_EQ(c->next(frame, message), FrameRead::kEnd);
}

TEST(BagSource, FilesThatAreNotWholeBagsAreClearErrors) {
  ScratchDir dir;
  {
    std::ofstream(dir / "text.bag") << "hello\n";
  }
  vsonar::Result<std::unique_ptr<BagSource>> text = BagSource::open(dir / "text.bag", {});
  ASSERT_FALSE(text.ok());
  EXPECT_EQ(text.error().rfind(dir / "text.bag" + ": not a ROS bag (", 0), 0u) << text.error();
  EXPECT_FALSE(vsonar_ros::looksLikeBag(dir / "text.bag"));

  const std::string whole = dir / "whole.bag";
  {
    rosbag::Bag bag(whole, rosbag::bagmode::Write);
    for (int k = 0; k < 20; ++k) {
      const ros::Time stamp(10.0 + k);
      bag.write("/camera/image_raw", stamp, greyImage(stamp, 64, 48));
    }
  }
  EXPECT_TRUE(vsonar_ros::looksLikeBag(whole));
  // Cut in the middle: the index at its end is gone (a recording killed).
  const std::string bytes = vsonar::testing::slurp(whole);
  std::ofstream(dir / "cut.bag", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  vsonar::Result<std::unique_ptr<BagSource>> cut = BagSource::open(dir / "cut.bag", {});
  ASSERT_FALSE(cut.ok());
  EXPECT_NE(cut.error().find(": a ROS bag that cannot be read ("), std::string::npos) << cut.error();
  EXPECT_NE(cut.error().find("rosbag reindex"), std::string::npos) << cut.error();

  vsonar::Result<std::unique_ptr<BagSource>> gone = BagSource::open(dir / "gone.bag", {});
  ASSERT_FALSE(gone.ok());
  EXPECT_EQ(gone.error(), dir / "gone.bag" + ": no such file");
}

// ---- vsonar run --input FILE.bag ---------------------------------------------------

json withoutName(const std::string& line) {
  json j = json::parse(line);
  j.erase("name");
  return j;
}

std::vector<std::string> lines(const std::string& path) {
  std::vector<std::string> out;
  std::ifstream in(path);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// The simulator's loop, recorded, as a bag (raw YUYV, camera_info, tf of the
// camera and of the odometry at its own 31.25 Hz): `vsonar run` on the bag
// answers line for line as the loop did (all but the frames' names).
TEST(BagRun, ABagOfASimRecordingReplaysLineForLine) {
  ScratchDir dir;
  // too_old_s not a multiple of the frame period: ROS stamps (sec + nsec) and
  // the simulator's differ in the last bit (replay.test says the same).
  const CommandRun sim =
      vsonar(dir, "sim --seconds 6 --seed 4 --moving-robots 1 --video 0 --record --set "
                  "model.too_old_s=3.98 -o " + (dir / "sim"));
  ASSERT_EQ(sim.code, 0) << sim.err;
  const std::string rec = dir / "sim/record";
  const std::string bag = dir / "rec.bag";
  ASSERT_EQ(std::system((std::string(RECORDING_TO_BAG) + " " + rec + " " + bag + " >/dev/null").c_str()),
            0);
  const CommandRun run = vsonar(dir, "run --config " + rec + "/config.yaml --input " + bag +
                                         " --model-png none -o " + (dir / "run.jsonl"));
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.err.find("frames from /camera/image_raw (151), camera_info from "
                         "/camera/camera_info"),
            std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("camera pose from tf base_footprint <- camera_optical_frame, odometry "
                         "from tf odom <- base_footprint"),
            std::string::npos)
      << run.err;
  const std::vector<std::string> want = lines(rec + "/sonar.jsonl");
  const std::vector<std::string> got = lines(dir / "run.jsonl");
  ASSERT_EQ(want.size(), 151u);
  ASSERT_EQ(got.size(), want.size());
  int finite = 0;
  for (std::size_t i = 0; i < want.size(); ++i) {
    ASSERT_EQ(withoutName(got[i]), withoutName(want[i])) << "frame " << i;
    const json line = json::parse(want[i]);
    for (const json& r : line["scan"]["ranges"]) finite += r.is_number();
  }
  EXPECT_GT(finite, 400) << "a sequence with obstacles in it";
  const json last = json::parse(got.back());
  EXPECT_GT(std::hypot(last["odometry"]["x_m"].get<double>(), last["odometry"]["y_m"].get<double>()),
            0.2)
      << "the robot moved";
  EXPECT_EQ(last["name"], "frame 150 (stamp 1006.000000000)");

  // A stamp ros::Time cannot hold: an error, and no half-written bag.
  EXPECT_NE(std::system((std::string(RECORDING_TO_BAG) + " " + rec + " " + (dir / "bad.bag") +
                         " --start 5e9 >/dev/null 2>&1")
                            .c_str()),
            0);
  EXPECT_FALSE(fs::exists(dir / "bad.bag"));

  // The same frames as JPEG (what `rosbag record` of image_raw/compressed
  // holds): close, not exact.
  const std::string jpeg = dir / "jpeg.bag";
  ASSERT_EQ(std::system((std::string(RECORDING_TO_BAG) + " " + rec + " " + jpeg +
                         " --compressed >/dev/null")
                            .c_str()),
            0);
  const CommandRun run_jpeg = vsonar(dir, "run --config " + rec + "/config.yaml --input " + jpeg +
                                              " --model-png none -o " + (dir / "jpeg.jsonl"));
  ASSERT_EQ(run_jpeg.code, 0) << run_jpeg.err;
  const std::vector<std::string> got_jpeg = lines(dir / "jpeg.jsonl");
  ASSERT_EQ(got_jpeg.size(), want.size());
  int rays = 0, agree = 0;
  for (std::size_t i = 0; i < want.size(); ++i) {
    const json a = json::parse(want[i])["scan"]["ranges"], b = json::parse(got_jpeg[i])["scan"]["ranges"];
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k, ++rays) {
      if (!a[k].is_number() || !b[k].is_number()) {
        agree += a[k] == b[k];
      } else {
        agree += std::abs(a[k].get<double>() - b[k].get<double>()) <=
                 0.1 * std::max(a[k].get<double>(), 0.01);
      }
    }
  }
  EXPECT_GT(agree, 0.8 * rays) << agree << " of " << rays << " rays agree";
}

// Bad bags and bad options: one line naming what is wrong, exit non-zero, and
// no output file.
TEST(BagRun, BadBagsAndOptionsFailBeforeAnyOutput) {
  ScratchDir dir;
  const std::string table = dir / "table.tm";
  ASSERT_EQ(vsonar(dir, "train --config " + vsonar::testing::sourceDir() +
                            "/config/robocup_aibo.yaml --image " + vsonar::testing::sourceDir() +
                            "/examples/data/field_train.png --labels " +
                            vsonar::testing::sourceDir() +
                            "/examples/data/field_train_labels.png -o " + table)
                .code,
            0);
  const std::string set = " --set colors.table=" + table;
  const std::string bag = dir / "b.bag";
  const vsonar::CameraInfo& camera = presetConfig().camera.camera_info;
  {
    rosbag::Bag out(bag, rosbag::bagmode::Write);
    for (int k = 0; k < 5; ++k) {
      const ros::Time stamp(10.0 + 0.04 * k);
      // Half the camera's width: no frame vision can use.
      sensor_msgs::CameraInfo info = vsonar_ros::toCameraInfoMsg(camera);
      info.header.stamp = stamp;
      out.write("/camera/camera_info", stamp, info);
      out.write("/camera/image_raw", stamp,
                greyImage(stamp, camera.image_width / 2, camera.image_height));
    }
  }
  { std::ofstream(dir / "text.bag") << "not a bag\n"; }
  const std::string out = dir / "run.jsonl";
  struct Case {
    std::string args, error;
    int code;
  };
  const std::vector<Case> cases = {
      {"--input " + (dir / "text.bag"), (dir / "text.bag") + ": not a ROS bag", 1},
      {"--input " + bag + " --image-topic /left", bag + ": no topic /left (the bag's image "
                                                        "topics: /camera/image_raw)", 1},
      {"--input " + bag + " --camera-info-topic /left/camera_info",
       bag + ": no sensor_msgs/CameraInfo on /left/camera_info", 1},
      {"--input " + bag + " --odometry x.csv", "--poses and --odometry are for videos and folders", 2},
      {"--input " + bag + " --fps 30", "--fps, --size and --format are for videos and folders", 2},
      {"--input " + vsonar::testing::sourceDir() + "/examples/recording/camera.avi --odom-frame x",
       "--image-topic, --camera-info-topic, --base-frame and --odom-frame are for a ROS bag", 2},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const CommandRun run = vsonar(dir, "run" + set + " " + c.args + " -o " + out);
    EXPECT_EQ(run.code, c.code) << run.err;
    EXPECT_NE(run.err.find("vsonar: error: " + c.error), std::string::npos) << run.err;
    EXPECT_FALSE(fs::exists(out)) << "no output before the stream";
  }
  // Every frame the wrong size for its camera_info: lines written, exit 1,
  // the first frame's reason in the error.
  const CommandRun run = vsonar(dir, "run" + set + " --input " + bag + " -o " + out);
  EXPECT_EQ(run.code, 1);
  EXPECT_NE(run.err.find("vision could use none of the 5 frames of " + bag +
                         " (the first: frame 0 (stamp 10.000000000): the image is 88x144 but the "
                         "camera_info 176x144)"),
            std::string::npos)
      << run.err;
  EXPECT_EQ(lines(out).size(), 5u);
  // --camera-info-topic none: the config's camera, the frames still the wrong size.
  const CommandRun config_camera =
      vsonar(dir, "run" + set + " --input " + bag + " --camera-info-topic none -o " + out);
  EXPECT_EQ(config_camera.code, 1);
  EXPECT_NE(config_camera.err.find("the config's camera_info (--camera-info-topic none)"),
            std::string::npos)
      << config_camera.err;
}

}  // namespace
