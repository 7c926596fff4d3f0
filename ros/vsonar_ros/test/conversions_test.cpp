// The message conversions, without a roscore: byte orders of the encodings,
// size and step checks, REP-117 values through LaserScan, frames, parameters.
#include "vsonar_ros/conversions.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "vsonar/camera.hpp"
#include "vsonar/config.hpp"
#include "vsonar/sim/arena.hpp"
#include "vsonar_ros/sim_node.hpp"

namespace vsonar_ros {
namespace {

std::vector<std::uint8_t> randomRgb(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> byte(0, 255);
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w) * h * 3);
  for (auto& b : rgb) b = static_cast<std::uint8_t>(byte(rng));
  return rgb;
}

TEST(Conversions, YuvEncodingsAreViewedInPlaceInTheirByteOrder) {
  sensor_msgs::Image yuyv, uyvy;
  yuyv.encoding = "yuv422_yuy2";
  uyvy.encoding = "yuv422";
  for (sensor_msgs::Image* m : {&yuyv, &uyvy}) {
    m->width = 2;
    m->height = 1;
    m->step = 4;
  }
  yuyv.data = {10, 20, 30, 40};  // Y0 U Y1 V
  uyvy.data = {20, 10, 40, 30};  // U Y0 V Y1
  std::vector<std::uint8_t> scratch;
  for (const sensor_msgs::Image* m : {&yuyv, &uyvy}) {
    vsonar::Result<vsonar::ImageView> v = imageView(*m, scratch);
    ASSERT_TRUE(v) << v.error();
    EXPECT_EQ(v->data, m->data.data()) << "no copy";
    const vsonar::Yuv a = vsonar::pixelAt(*v, 0, 0), b = vsonar::pixelAt(*v, 1, 0);
    EXPECT_EQ(a.y, 10);
    EXPECT_EQ(b.y, 30);
    EXPECT_EQ(a.u, 20);
    EXPECT_EQ(a.v, 40);
    EXPECT_EQ(b.u, 20);
  }
  EXPECT_TRUE(scratch.empty());
}

TEST(Conversions, RgbAndBgrGiveTheSameYuvAndHonourTheStep) {
  const int w = 5, h = 3;
  const std::vector<std::uint8_t> rgb = randomRgb(w, h, 7);
  sensor_msgs::Image a, b;
  ASSERT_TRUE(fromRgb(rgb, w, h, "rgb8", a));
  ASSERT_TRUE(fromRgb(rgb, w, h, "bgr8", b));
  // A padded step: two extra bytes per row.
  sensor_msgs::Image padded = b;
  padded.step = b.step + 2;
  padded.data.clear();
  for (int y = 0; y < h; ++y) {
    padded.data.insert(padded.data.end(), b.data.begin() + y * b.step,
                       b.data.begin() + (y + 1) * b.step);
    padded.data.push_back(0xEE);
    padded.data.push_back(0xEE);
  }
  std::vector<std::uint8_t> sa, sb;
  vsonar::Result<vsonar::ImageView> va = imageView(a, sa), vb = imageView(padded, sb);
  ASSERT_TRUE(va);
  ASSERT_TRUE(vb);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const vsonar::Yuv p = vsonar::pixelAt(*va, x, y), q = vsonar::pixelAt(*vb, x, y);
      const std::uint8_t* c = &rgb[(static_cast<std::size_t>(y) * w + x) * 3];
      const vsonar::Yuv e = vsonar::rgbToYuv(c[0], c[1], c[2]);
      EXPECT_EQ(p.y, e.y);
      EXPECT_EQ(p.u, e.u);
      EXPECT_EQ(p.v, e.v);
      EXPECT_EQ(q.y, e.y);
      EXPECT_EQ(q.u, e.u);
      EXPECT_EQ(q.v, e.v);
    }
  }
}

TEST(Conversions, FromRgbToYuv422KeepsLumaAndAveragesChromaPerPair) {
  const int w = 4, h = 2;
  const std::vector<std::uint8_t> rgb = randomRgb(w, h, 3);
  for (const char* enc : {"yuv422", "yuv422_yuy2"}) {
    sensor_msgs::Image m;
    ASSERT_TRUE(fromRgb(rgb, w, h, enc, m));
    EXPECT_EQ(m.step, 8u);
    std::vector<std::uint8_t> scratch;
    vsonar::Result<vsonar::ImageView> v = imageView(m, scratch);
    ASSERT_TRUE(v);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const std::uint8_t* c = &rgb[(static_cast<std::size_t>(y) * w + x) * 3];
        const std::uint8_t* d = &rgb[(static_cast<std::size_t>(y) * w + (x ^ 1)) * 3];
        const vsonar::Yuv e = vsonar::rgbToYuv(c[0], c[1], c[2]);
        const vsonar::Yuv f = vsonar::rgbToYuv(d[0], d[1], d[2]);
        const vsonar::Yuv p = vsonar::pixelAt(*v, x, y);
        EXPECT_EQ(p.y, e.y) << enc;
        EXPECT_EQ(p.u, (e.u + f.u + 1) / 2) << enc;
        EXPECT_EQ(p.v, (e.v + f.v + 1) / 2) << enc;
      }
    }
  }
}

TEST(Conversions, BadImagesAreRefusedWithWhatIsWrong) {
  std::vector<std::uint8_t> scratch;
  sensor_msgs::Image m;
  m.width = 4;
  m.height = 2;
  m.encoding = "mono8";
  m.step = 4;
  m.data.assign(8, 0);
  EXPECT_NE(imageView(m, scratch).error().find("unsupported encoding 'mono8'"), std::string::npos);
  m.encoding = "rgb8";
  EXPECT_NE(imageView(m, scratch).error().find("step 4 bytes is less than"), std::string::npos);
  m.step = 12;
  EXPECT_NE(imageView(m, scratch).error().find("data holds 8 bytes"), std::string::npos);
  m.encoding = "yuv422";
  m.width = 3;
  m.step = 6;
  m.data.assign(12, 0);
  EXPECT_NE(imageView(m, scratch).error().find("even width"), std::string::npos);
  m.width = 0;
  EXPECT_NE(imageView(m, scratch).error().find("empty image"), std::string::npos);
}

TEST(Conversions, AnImageBeyondTheSizeLimitIsRefusedBeforeItsCopyIsMade) {
  std::vector<std::uint8_t> scratch;
  sensor_msgs::Image m;
  m.encoding = "rgb8";  // the encoding that is converted into the scratch buffer
  m.width = vsonar::kMaxImageSide + 2;
  m.height = 1;
  m.step = m.width * 3;
  m.data.assign(m.step, 7);  // the data is all there: only the size is too much
  const std::string e = imageView(m, scratch).error();
  EXPECT_NE(e.find("8192"), std::string::npos) << e;
  EXPECT_EQ(scratch.capacity(), 0u) << "the copy was made before the size was checked";
  m.width = 0xffffffffu;  // no int wrap-around into a small or negative width
  EXPECT_NE(imageView(m, scratch).error().find("8192"), std::string::npos);
  EXPECT_EQ(scratch.capacity(), 0u);
}

TEST(Conversions, LaserScanCarriesRep117ValuesOnTheModelsGrid) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> ranges{1.5, inf, -inf, std::nan(""), 0.25};
  sensor_msgs::LaserScan s;
  toLaserScan(ranges, 0.1, 0.0, 3.0, s);
  ASSERT_EQ(s.ranges.size(), 5u);
  EXPECT_FLOAT_EQ(s.angle_min, 0.0f);
  EXPECT_FLOAT_EQ(s.angle_max, 0.4f);
  EXPECT_FLOAT_EQ(s.angle_increment, 0.1f);
  EXPECT_FLOAT_EQ(s.range_max, 3.0f);
  EXPECT_FLOAT_EQ(s.ranges[0], 1.5f);
  EXPECT_TRUE(std::isinf(s.ranges[1]) && s.ranges[1] > 0);
  EXPECT_TRUE(std::isinf(s.ranges[2]) && s.ranges[2] < 0);
  EXPECT_TRUE(std::isnan(s.ranges[3]));
  EXPECT_TRUE(s.intensities.empty());
}

TEST(Conversions, CameraFromOpticalUndoesTheOpticalRotation) {
  const Eigen::Isometry3d robot_T_camera = Eigen::Translation3d(0.1, -0.02, 0.25) *
                                           Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) *
                                           Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitY());
  const Eigen::Isometry3d back = cameraFromOptical(vsonar::robotTOptical(robot_T_camera));
  EXPECT_TRUE(back.isApprox(robot_T_camera, 1e-12));
  // The optical frame looks along the body's x axis.
  const Eigen::Isometry3d optical = vsonar::robotTOptical(Eigen::Isometry3d::Identity());
  EXPECT_TRUE((optical.linear() * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitX()));
}

TEST(Conversions, PlanarPoseOfAnOdometryTransform) {
  const Eigen::Isometry3d t =
      Eigen::Translation3d(1.0, 2.0, 0.0) * Eigen::AngleAxisd(-2.5, Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d p = planarPose(t);
  EXPECT_NEAR(p.x(), 1.0, 1e-12);
  EXPECT_NEAR(p.y(), 2.0, 1e-12);
  EXPECT_NEAR(p.z(), -2.5, 1e-12);
}

TEST(Conversions, CameraInfoRoundTripsToTheSameIntrinsics) {
  vsonar::CameraInfo info;  // the default 176x144 pinhole
  info.distortion_model = "plumb_bob";
  info.distortion_coefficients = {1, 5, {-0.2, 0.05, 0.001, -0.002, 0.0}};
  const sensor_msgs::CameraInfo msg = toCameraInfoMsg(info);
  EXPECT_EQ(msg.width, 176u);
  EXPECT_EQ(msg.K[0], info.camera_matrix.data[0]);
  const vsonar::CameraInfo back = fromCameraInfoMsg(msg);
  EXPECT_EQ(back.distortion_model, "plumb_bob");
  EXPECT_EQ(back.distortion_coefficients.data, info.distortion_coefficients.data);
  EXPECT_EQ(back.camera_matrix.data, info.camera_matrix.data);
  EXPECT_TRUE(vsonar::toIntrinsics(back));
  // A driver's camera_info without calibration: no model, no coefficients = pinhole.
  sensor_msgs::CameraInfo bare = msg;
  bare.distortion_model.clear();
  bare.D.clear();
  EXPECT_EQ(fromCameraInfoMsg(bare).distortion_model, "none");
  // Mismatch with the image.
  sensor_msgs::Image image;
  image.width = 320;
  image.height = 144;
  EXPECT_NE(
      checkCameraInfo(msg, image).error().find("camera_info is 176x144 but the image is 320x144"),
      std::string::npos);
}

TEST(Conversions, ParametersBecomeYamlValues) {
  EXPECT_EQ(*yamlOfParam(XmlRpc::XmlRpcValue(true)), "true");
  EXPECT_EQ(*yamlOfParam(XmlRpc::XmlRpcValue(3)), "3");
  EXPECT_EQ(*yamlOfParam(XmlRpc::XmlRpcValue(0.1)), "0.10000000000000001");
  EXPECT_EQ(*yamlOfParam(XmlRpc::XmlRpcValue(std::string("on \"x\""))), "\"on \\\"x\\\"\"");
  XmlRpc::XmlRpcValue list;
  list[0] = 0.0;
  list[1] = std::string("ball");
  EXPECT_EQ(*yamlOfParam(list), "[0, \"ball\"]");
  XmlRpc::XmlRpcValue map;
  map["a"] = 1;
  EXPECT_FALSE(yamlOfParam(map));
}

}  // namespace
}  // namespace vsonar_ros

// sim_node's world (~world, ~seed, ~obstacles, ~moving_robots, ~mats): the
// arena with the mats the CLI's --mats gives, and clear errors.
TEST(SimWorld, MatsJoinTheArenaAndBadCountsAreClearErrors) {
  std::vector<std::string> warnings;
  const vsonar::sim::RobotOptions robot;
  const vsonar::Result<vsonar::sim::World> plain =
      vsonar_ros::makeSimWorld({"", 55, 8, 0, 0}, robot, warnings);
  const vsonar::Result<vsonar::sim::World> matted =
      vsonar_ros::makeSimWorld({"", 55, 8, 0, 3}, robot, warnings);
  ASSERT_TRUE(plain.ok()) << plain.error();
  ASSERT_TRUE(matted.ok()) << matted.error();
  // vsonar sim --mats 3's arena (tests/sim_test.cpp checks the mats themselves).
  EXPECT_EQ(matted->scene.regions.size(), plain->scene.regions.size() + 3);
  EXPECT_EQ(matted->scene.regions.size(),
            vsonar::sim::defaultWorld(55, 8, 0, 3).scene.regions.size());
  EXPECT_EQ(matted->scene.boxes.size(), plain->scene.boxes.size());  // mats are flat

  auto error = [&](const vsonar_ros::SimWorldParams& p) {
    const vsonar::Result<vsonar::sim::World> w = vsonar_ros::makeSimWorld(p, robot, warnings);
    return w.ok() ? std::string("(no error)") : w.error();
  };
  EXPECT_EQ(error({"", 1, 8, 0, 11}), "~mats must be 0..10, got 11");
  EXPECT_EQ(error({"", 1, 8, 0, -1}), "~mats must be 0..10, got -1");
  EXPECT_EQ(error({"", 1, -1, 0, 0}), "~obstacles must be 0..40, got -1");
  EXPECT_EQ(error({"", 1, 41, 0, 0}), "~obstacles must be 0..40, got 41");
  EXPECT_EQ(error({"", 1, 8, 21, 0}), "~moving_robots must be 0..20, got 21");
  const std::string world = std::string(VSONAR_ROS_TEST_DIR) + "/worlds/one_box.yaml";
  EXPECT_NE(error({world, 1, 8, 0, 2}).find("~mats is for the paper's arena"), std::string::npos);
  warnings.assign(1, "left over");
  EXPECT_TRUE(vsonar_ros::makeSimWorld({world, 1, 8, 0, 0}, robot, warnings).ok());
  EXPECT_TRUE(warnings.empty());  // cleared: one_box.yaml warns of nothing
  EXPECT_NE(error({"/nonexistent/world.yaml", 1, 8, 0, 0}), "(no error)");
}
