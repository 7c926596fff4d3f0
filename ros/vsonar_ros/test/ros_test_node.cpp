// rostests of vsonar_node (SPEC §6): each .test file starts a clean roscore
// (rostest), the nodes under test, and this binary with a --gtest_filter.
//
//   scan_truth.test   sim_node + vsonar_node wandering: scan vs the simulator's exact truth
//   turned_away.test  an obstacle turned away from stays in the scan (the paper's Figure 5)
//   bad_input.test    vsonar_node alone, fed by this node: REP-117 values against an
//                     analytic scene in all four encodings, and bad input of every kind
//                     (a throttled warning, the message skipped, the node alive)
//   whole_loop.test   vsonar.launch sim:=true nodelet:=true: the loop drives, no collision
//   replay.test       vsonar_node fed, in lockstep on /clock, what the simulator's own
//                     sonar loop got: the same scans and commands, frame by frame
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <rosgraph_msgs/Log.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Int32.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <dirent.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "vsonar/angles.hpp"
#include "vsonar/camera.hpp"
#include "vsonar/io/config_io.hpp"
#include "vsonar/io/tm_file.hpp"
#include "vsonar/sim/arena.hpp"
#include "vsonar/sim/closed_loop.hpp"
#include "vsonar/sim/scene.hpp"
#include "vsonar/sim_io/world_io.hpp"
#include "vsonar/vision.hpp"
#include "vsonar_ros/conversions.hpp"

namespace {

using vsonar::kDeg;

// Spins the callbacks until `done` or `timeout_s` of wall time.
bool spinUntil(const std::function<bool()>& done, double timeout_s) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (ros::ok() && ros::WallTime::now() < end) {
    ros::spinOnce();
    if (done()) return true;
    ros::WallDuration(0.002).sleep();
  }
  return done();
}

// Spins for `seconds` of ROS time: the simulation's under /use_sim_time (the
// sim tests: however slowly the machine runs it), else the wall clock's.
void spinFor(double seconds) {
  if (!ros::Time::isSimTime()) {
    spinUntil([] { return false; }, seconds);
    return;
  }
  ASSERT_TRUE(spinUntil([] { return !ros::Time::now().isZero(); }, 30.0)) << "no /clock";
  const ros::Time end = ros::Time::now() + ros::Duration(seconds);
  // The wall clock only guards against a simulator that stopped.
  EXPECT_TRUE(spinUntil([&] { return ros::Time::now() >= end; }, 60.0 + 20.0 * seconds))
      << "the simulated clock stopped";
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * (v.size() - 1))];
}

std::uint64_t key(const ros::Time& t) { return t.toNSec(); }

void expectScanLayout(const sensor_msgs::LaserScan& s, float range_max = 20.0f) {  // the preset's
  EXPECT_EQ(s.header.frame_id, "base_footprint");
  EXPECT_EQ(s.ranges.size(), 72u);
  EXPECT_FLOAT_EQ(s.angle_min, 0.0f);
  EXPECT_NEAR(s.angle_increment, 5 * kDeg, 1e-6);
  EXPECT_NEAR(s.angle_max, 355 * kDeg, 1e-5);
  EXPECT_FLOAT_EQ(s.range_max, range_max);
}

// Scans and the simulator's truth, matched by stamp.
struct ScanPairs {
  std::map<std::uint64_t, sensor_msgs::LaserScan> truth;
  std::vector<std::pair<sensor_msgs::LaserScan, sensor_msgs::LaserScan>> pairs;  // scan, truth
  std::vector<sensor_msgs::LaserScan> pending;
  sensor_msgs::LaserScan last_scan;
  bool have_scan = false;

  void onTruth(const sensor_msgs::LaserScanConstPtr& t) {
    truth[key(t->header.stamp)] = *t;
    match();
  }
  void onScan(const sensor_msgs::LaserScanConstPtr& s) {
    last_scan = *s;
    have_scan = true;
    pending.push_back(*s);
    match();
  }
  void match() {
    for (auto it = pending.begin(); it != pending.end();) {
      auto t = truth.find(key(it->header.stamp));
      if (t == truth.end()) {
        ++it;
        continue;
      }
      pairs.emplace_back(*it, t->second);
      it = pending.erase(it);
    }
  }
};

// --- scan_truth.test ---------------------------------------------------------

TEST(SimScan, MatchesTheSimulatorsTruthWhileWandering) {
  ros::NodeHandle nh;
  ScanPairs p;
  ros::Subscriber s1 = nh.subscribe("/scan", 500, &ScanPairs::onScan, &p);
  ros::Subscriber s2 = nh.subscribe("/vsonar_sim/true_scan", 500, &ScanPairs::onTruth, &p);
  // Where the camera looked at each scan's stamp: tf base_footprint <- its
  // optical frame, and its horizontal field from camera_info.
  tf2_ros::Buffer tf(ros::Duration(120.0));
  tf2_ros::TransformListener listener(tf);
  sensor_msgs::CameraInfo info;
  ros::Subscriber s3 = nh.subscribe<sensor_msgs::CameraInfo>(
      "/camera/camera_info", 5, [&](const sensor_msgs::CameraInfoConstPtr& m) { info = *m; });
  ASSERT_TRUE(spinUntil([&] { return p.have_scan && info.width > 0; }, 30.0))
      << "no /scan or no /camera/camera_info within 30 s";
  spinFor(2.0);  // the head has swept its range, the model holds what it saw
  p.pairs.clear();
  ASSERT_TRUE(spinUntil([&] { return p.pairs.size() >= 150; }, 30.0))
      << "only " << p.pairs.size() << " scans matched a true scan by stamp";

  // The truth is the nearest object along each slice's centre, seen or not; the
  // scan holds what the camera saw. In view they must agree. Out of view the
  // scan is memory: an object the camera never saw (passed while it looked the
  // other way, a thin pole that the centre ray starts to clip as the robot
  // turns) is not in it, and the error there is the path's, not the node's
  // (p95 0.85-1.0 m out of view over 60 s runs of vsonar sim, 0.05 m in view;
  // the p95 over all slices failed CI at 0.28 m on one unlucky path). So the
  // tails are asserted in view (35-38 mm measured here), the median everywhere,
  // and memory gets a loose bound: the p95 over all slices below 0.5 m
  // (72-109 mm measured; turned_away.test checks one remembered box closely).
  std::vector<double> errors, in_view;
  int missed_near = 0, phantom = 0, behind_not_nan = 0, samples = 0, looked_up = 0;
  std::string tf_error;
  for (const auto& [scan, truth] : p.pairs) {
    expectScanLayout(scan, 3.0f);  // scan_truth.test scans to 3 m
    ASSERT_EQ(truth.ranges.size(), scan.ranges.size());
    // Slices whose centre lies half a slice inside the camera's horizontal
    // field (the preset's camera: centred, no roll; its optical +Z looks ahead).
    const double half_view =
        std::atan(0.5 * info.width / info.K[0]) - 0.5 * static_cast<double>(scan.angle_increment);
    double camera_yaw = std::numeric_limits<double>::quiet_NaN();
    try {
      const Eigen::Isometry3d base_T_optical = tf2::transformToEigen(
          tf.lookupTransform(scan.header.frame_id, info.header.frame_id, scan.header.stamp));
      const Eigen::Vector3d axis = base_T_optical.linear() * Eigen::Vector3d::UnitZ();
      camera_yaw = std::atan2(axis.y(), axis.x());
      ++looked_up;
    } catch (const tf2::TransformException& e) {
      if (tf_error.empty()) tf_error = e.what();
    }
    for (std::size_t k = 0; k < scan.ranges.size(); ++k) {
      const double s = scan.ranges[k], t = truth.ranges[k];
      ++samples;
      if (std::isfinite(s) && std::isfinite(t)) {
        errors.push_back(std::abs(s - t));
        const double angle = scan.angle_min + static_cast<double>(k) * scan.angle_increment;
        if (std::abs(std::remainder(angle - camera_yaw, 2 * M_PI)) < half_view)
          in_view.push_back(std::abs(s - t));
      }
      if (s == std::numeric_limits<float>::infinity() && t < 1.0) ++missed_near;
      if (std::isfinite(s) && !std::isfinite(t)) ++phantom;
    }
    // Straight behind: never in view of a camera panning ±45° (±73° with its field).
    if (!std::isnan(scan.ranges[36])) ++behind_not_nan;
  }
  EXPECT_GE(looked_up, static_cast<int>(p.pairs.size()) * 9 / 10)
      << "no camera pose in tf at most scans' stamps: " << tf_error;
  ASSERT_GT(errors.size(), 1000u);
  ASSERT_GT(in_view.size(), 300u);
  const double median = percentile(errors, 0.5), p95 = percentile(in_view, 0.95),
               p95_everywhere = percentile(errors, 0.95);
  RecordProperty("median_error_mm", static_cast<int>(median * 1000));
  RecordProperty("p95_in_view_error_mm", static_cast<int>(p95 * 1000));
  std::printf(
      "scan vs truth: %zu ranges, median %.1f mm; in view %zu, p95 %.1f mm (everywhere %.1f mm); "
      "missed near %d, phantom %d of %d\n",
      errors.size(), median * 1000, in_view.size(), p95 * 1000, p95_everywhere * 1000, missed_near,
      phantom, samples);
  EXPECT_LT(median, 0.03);
  EXPECT_LT(p95, 0.10);  // 35-38 mm measured, with and without a busy CPU
  EXPECT_LT(p95_everywhere, 0.5) << "the memory out of view is far off";
  EXPECT_LE(missed_near, samples / 100) << "+inf where an obstacle stood within 1 m";
  EXPECT_LE(phantom, samples / 100) << "a finite range where nothing stands";
  EXPECT_EQ(behind_not_nan, 0) << "the unseen slice behind must be NaN (REP 117)";
}

// --- turned_away.test --------------------------------------------------------

TEST(SimScan, AnObstacleTurnedAwayFromStaysInTheScan) {
  ros::NodeHandle nh;
  ScanPairs p;
  ros::Subscriber s1 = nh.subscribe("/scan", 500, &ScanPairs::onScan, &p);
  ros::Subscriber s2 = nh.subscribe("/vsonar_sim/true_scan", 500, &ScanPairs::onTruth, &p);
  ros::Publisher cmd = nh.advertise<geometry_msgs::Twist>("/cmd_vel", 5);
  // The box of one_box.yaml: at (0.9, 0.3), 18° to the left, in view.
  auto boxSlice = [](const sensor_msgs::LaserScan& truth) {
    int best = -1;
    for (std::size_t k = 0; k < truth.ranges.size(); ++k)
      if (truth.ranges[k] < 2.0f && (best < 0 || truth.ranges[k] < truth.ranges[best]))
        best = static_cast<int>(k);
    return best;
  };
  auto seenNear = [&](int slice, double tolerance_m) {
    if (p.pairs.empty()) return false;
    const auto& [scan, truth] = p.pairs.back();
    for (int d = -1; d <= 1; ++d) {
      const std::size_t k = static_cast<std::size_t>((slice + d + 72) % 72);
      if (std::isfinite(scan.ranges[k]) && std::isfinite(truth.ranges[k]) &&
          std::abs(scan.ranges[k] - truth.ranges[k]) < tolerance_m)
        return true;
    }
    return false;
  };
  ASSERT_TRUE(spinUntil([&] { return !p.pairs.empty(); }, 30.0)) << "no /scan within 30 s";
  ASSERT_TRUE(spinUntil([&] { return seenNear(boxSlice(p.pairs.back().second), 0.05); }, 10.0))
      << "the box ahead is not in the scan";
  const int before = boxSlice(p.pairs.back().second);
  EXPECT_NEAR(before * 5.0, 18.4, 5.0);
  // Turn right until the box is 80° further left (out of the ±28° view).
  geometry_msgs::Twist turn;
  turn.angular.z = -0.8;
  const bool turned = spinUntil(
      [&] {
        cmd.publish(turn);
        ros::WallDuration(0.04).sleep();
        return !p.pairs.empty() && boxSlice(p.pairs.back().second) * 5 >= 95;
      },
      15.0);
  cmd.publish(geometry_msgs::Twist());
  ASSERT_TRUE(turned) << "the robot did not turn (cmd_vel to sim_node)";
  spinFor(0.5);
  const int after = boxSlice(p.pairs.back().second);
  EXPECT_GE(after * 5, 95) << "the box should be far out of view now";
  EXPECT_TRUE(seenNear(after, 0.12))
      << "the box, out of view, is no longer in the scan at " << after * 5 << "°";
  // Where the robot looks now the floor is free (+inf); straight behind unseen (NaN).
  const sensor_msgs::LaserScan& scan = p.pairs.back().first;
  EXPECT_EQ(scan.ranges[0], std::numeric_limits<float>::infinity());
  EXPECT_TRUE(std::isnan(scan.ranges[36]));
}

// --- bad_input.test ------------------------------------------------------------

// Lazy: no output wanted, no image taken (image_transport subscribes on demand).
TEST(BadInput, ALazyNodeTakesImagesOnlyWhileSomethingListens) {
  ros::NodeHandle nh;
  ros::Publisher images = nh.advertise<sensor_msgs::Image>("/camera/image_raw", 2);
  spinFor(2.0);
  EXPECT_EQ(images.getNumSubscribers(), 0u) << "vsonar takes images nobody wants";
  {
    ros::Subscriber scan = nh.subscribe<sensor_msgs::LaserScan>(
        "/scan", 1, [&](const sensor_msgs::LaserScanConstPtr&) { (void)images; });
    EXPECT_TRUE(spinUntil([&] { return images.getNumSubscribers() > 0; }, 10.0))
        << "a /scan subscriber should make vsonar take images";
  }
  EXPECT_TRUE(spinUntil([&] { return images.getNumSubscribers() == 0; }, 10.0))
      << "the last /scan subscriber gone, vsonar should let the images go";
}

// Feeds vsonar_node rendered frames of one_box.yaml with tf, and listens to
// its scans and its warnings on /rosout.
class Feeder {
 public:
  Feeder() : pnh_("~") {
    std::string config_path, world_path;
    pnh_.getParam("config", config_path);
    pnh_.getParam("world", world_path);
    pnh_.getParam("table", table_path_);
    vsonar::Result<vsonar::io::LoadedConfig> loaded = vsonar::io::loadConfig(config_path, {});
    if (!loaded) throw std::runtime_error(loaded.error());
    config_ = loaded->config;
    vsonar::Result<vsonar::io::LoadedWorld> world = vsonar::io::loadWorld(world_path, 1);
    if (!world) throw std::runtime_error(world.error());
    world_ = world->world;
    vsonar::Result<vsonar::ColorTable> table =
        vsonar::sim::trainOnWorld(config_, world_, vsonar::sim::SimOptions::plain());
    if (!table) throw std::runtime_error(table.error());
    vsonar::io::TmFile file;
    file.table = *table;
    if (vsonar::Status s = vsonar::io::writeTmFile(table_path_, file); !s)
      throw std::runtime_error(s.error());
    vsonar::Result<vsonar::VisionPipeline> pipeline =
        vsonar::VisionPipeline::create(config_, *table);
    if (!pipeline) throw std::runtime_error(pipeline.error());
    robot_T_camera_ = pipeline->configuredPose();
    vsonar::Result<vsonar::PlacedCamera> placed =
        vsonar::PlacedCamera::create(pipeline->camera(), robot_T_camera_);
    if (!placed) throw std::runtime_error(placed.error());
    camera_position_ = placed->position();
    vsonar::sim::Renderer renderer(pipeline->camera());
    renderer.render(world_.scene, *placed, vsonar::sim::RenderOptions::plain(), rgb_);
    width_ = pipeline->camera().width();
    height_ = pipeline->camera().height();

    image_pub_ = nh_.advertise<sensor_msgs::Image>("/camera/image_raw", 20);
    info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("/camera/camera_info", 20);
    scan_sub_ = nh_.subscribe("/scan", 100, &Feeder::onScan, this);
    log_sub_ = nh_.subscribe("/rosout", 200, &Feeder::onLog, this);
  }

  // True range of the avoid set along slice k (the robot stands at the start).
  double truth(int k) const {
    double best = std::numeric_limits<double>::infinity();
    for (const std::string& type : config_.behavior.avoid_types) {
      const std::optional<double> r =
          vsonar::sim::trueRangeFrom(world_.scene, camera_position_, world_.start.translation(),
                                     k * 5 * kDeg, type, config_.scan.max_range_m);
      if (r) best = std::min(best, *r);
    }
    return best;
  }

  struct Frame {
    std::string encoding = "yuv422_yuy2";
    std::string frame_id = "camera_optical_frame";
    int info_width = 0;         // 0: the image's
    bool uncalibrated = false;  // K all zero, as an uncalibrated driver sends
    bool with_tf = true;
    double odom_x = 0.0;
    double camera_x = 0.0;    // of base_footprint <- camera_link (NaN: a broken tf)
    double tf_ahead_s = 0.0;  // tf stamped this much after the image (a time jump)
    // Last word on the messages: a lying step, size, encoding or K.
    std::function<void(sensor_msgs::Image&, sensor_msgs::CameraInfo&)> lie;
  };

  void publish(const ros::Time& stamp, const Frame& f) {
    if (f.with_tf) {
      const ros::Time tf_stamp = stamp + ros::Duration(f.tf_ahead_s);
      const Eigen::Isometry3d odom_T_base(Eigen::Translation3d(f.odom_x, 0, 0));
      tf_.sendTransform(
          vsonar_ros::toTransformMsg(odom_T_base, "odom", "base_footprint", tf_stamp));
      Eigen::Isometry3d robot_T_camera = robot_T_camera_;
      robot_T_camera.translation().x() += f.camera_x;
      tf_.sendTransform(
          vsonar_ros::toTransformMsg(robot_T_camera, "base_footprint", "camera_link", tf_stamp));
      tf_.sendTransform(
          vsonar_ros::toTransformMsg(vsonar::robotTOptical(Eigen::Isometry3d::Identity()),
                                     "camera_link", "camera_optical_frame", tf_stamp));
    }
    sensor_msgs::Image image;
    if (f.encoding == "mono8") {
      image.encoding = "mono8";
      image.width = static_cast<std::uint32_t>(width_);
      image.height = static_cast<std::uint32_t>(height_);
      image.step = image.width;
      image.data.assign(image.step * image.height, 100);
    } else {
      EXPECT_TRUE(vsonar_ros::fromRgb(rgb_, width_, height_, f.encoding, image));
    }
    image.header.stamp = stamp;
    image.header.frame_id = f.frame_id;
    sensor_msgs::CameraInfo info = vsonar_ros::toCameraInfoMsg(config_.camera.camera_info);
    info.header = image.header;
    if (f.info_width > 0) info.width = static_cast<std::uint32_t>(f.info_width);
    if (f.uncalibrated) info.K.fill(0.0);
    if (f.lie) f.lie(image, info);
    info_pub_.publish(info);
    image_pub_.publish(image);
  }

  // Publishes `n` frames at 25 Hz from `t0`; returns the stamps.
  std::vector<ros::Time> feed(ros::Time& t, int n, const Frame& f) {
    std::vector<ros::Time> stamps;
    for (int i = 0; i < n; ++i) {
      t += ros::Duration(0.04);
      publish(t, f);
      stamps.push_back(t);
      spinFor(0.04);
    }
    return stamps;
  }

  // Waits for vsonar_node, feeds it 5 good frames from now (`t` the last
  // stamp) and waits for their scan; false when none came.
  bool startScanning(ros::Time& t) {
    waitForSubscribers();
    t = ros::Time::now();
    const std::vector<ros::Time> ok = feed(t, 5, Frame{});
    return spinUntil([&] { return scanned(ok.back()); }, 5.0);
  }
  bool scanned(const ros::Time& t) const { return scans_.count(key(t)) > 0; }
  const sensor_msgs::LaserScan& scanAt(const ros::Time& t) const { return scans_.at(key(t)); }
  int warningsWith(const std::string& text) const {
    int n = 0;
    for (const std::string& w : warnings_) n += w.find(text) != std::string::npos;
    return n;
  }
  int scanCount() const { return static_cast<int>(scans_.size()); }
  int width() const { return width_; }
  int height() const { return height_; }
  void waitForSubscribers() {
    spinUntil(
        [&] { return image_pub_.getNumSubscribers() > 0 && info_pub_.getNumSubscribers() > 0; },
        20.0);
    spinFor(0.5);
  }

 private:
  void onScan(const sensor_msgs::LaserScanConstPtr& s) { scans_[key(s->header.stamp)] = *s; }
  void onLog(const rosgraph_msgs::LogConstPtr& log) {
    if (log->name == "/vsonar" && log->level == rosgraph_msgs::Log::WARN)
      warnings_.push_back(log->msg);
  }

  ros::NodeHandle nh_, pnh_;
  std::string table_path_;
  vsonar::Config config_;
  vsonar::sim::World world_;
  Eigen::Isometry3d robot_T_camera_ = Eigen::Isometry3d::Identity();
  Eigen::Vector3d camera_position_{0, 0, 0};
  std::vector<std::uint8_t> rgb_;
  int width_ = 0, height_ = 0;
  ros::Publisher image_pub_, info_pub_;
  ros::Subscriber scan_sub_, log_sub_;
  tf2_ros::TransformBroadcaster tf_;
  std::map<std::uint64_t, sensor_msgs::LaserScan> scans_;
  std::vector<std::string> warnings_;
};

TEST(BadInput, Rep117ValuesInEveryEncodingAgainstAnAnalyticScene) {
  Feeder feeder;
  feeder.waitForSubscribers();
  ros::Time t = ros::Time::now();
  const double box_truth = feeder.truth(4);  // 20°: the box
  ASSERT_TRUE(std::isfinite(box_truth));
  ASSERT_FALSE(std::isfinite(feeder.truth(0)));  // straight ahead: nothing within 3 m
  for (const char* encoding : {"yuv422_yuy2", "yuv422", "rgb8", "bgr8"}) {
    Feeder::Frame f;
    f.encoding = encoding;
    const std::vector<ros::Time> stamps = feeder.feed(t, 5, f);
    ASSERT_TRUE(spinUntil([&] { return feeder.scanned(stamps.back()); }, 5.0))
        << encoding << ": no scan";
    const sensor_msgs::LaserScan& scan = feeder.scanAt(stamps.back());
    expectScanLayout(scan, 2.5f);  // bad_input.test overrides scan/max_range_m
    EXPECT_EQ(scan.header.stamp, stamps.back()) << "the scan carries the image's stamp";
    EXPECT_NEAR(scan.ranges[4], box_truth, 0.05) << encoding;
    EXPECT_EQ(scan.ranges[0], std::numeric_limits<float>::infinity())
        << encoding << ": free floor ahead is +inf";
    EXPECT_TRUE(std::isnan(scan.ranges[36])) << encoding << ": behind, unseen, is NaN";
    EXPECT_TRUE(std::isnan(scan.ranges[18])) << encoding << ": 90° left, unseen, is NaN";
  }
}

TEST(BadInput, EachKindSkipsTheMessageWithAThrottledWarning) {
  Feeder feeder;
  ros::Time t;
  ASSERT_TRUE(feeder.startScanning(t)) << "no scan";
  Feeder::Frame good;
  std::vector<ros::Time> ok;

  struct Case {
    const char* name;
    Feeder::Frame frame;
    const char* warning;
    // tf2 drops a NaN transform itself (TF_NAN_INPUT); an image whose stamp
    // lies between two good odometry samples is then served by interpolation.
    bool all_skipped = true;
    // tf arriving later fills in (interpolates) an image's pose: a pause
    // before the good frames makes the bad ones wait their whole tf timeout.
    double pause_s = 0.0;
  };
  std::vector<Case> cases;
  {
    Case c{"unsupported encoding", good, "unsupported encoding 'mono8'"};
    c.frame.encoding = "mono8";
    cases.push_back(c);
  }
  {
    Case c{"camera_info of another size", good, "camera_info is 320x144 but the image is 176x144"};
    c.frame.info_width = 320;
    cases.push_back(c);
  }
  {
    Case c{"an uncalibrated camera_info", good, "camera_info: camera.camera_info.camera_matrix"};
    c.frame.uncalibrated = true;
    cases.push_back(c);
  }
  {
    Case c{"an unknown camera frame", good, "no camera pose (base_footprint <- nowhere_optical)"};
    c.frame.frame_id = "nowhere_optical";
    cases.push_back(c);
  }
  {
    Case c{"no tf at the stamp", good, "no camera pose"};
    c.frame.with_tf = false;
    c.pause_s = 2.0;
    cases.push_back(c);
  }
  {
    Case c{"NaN odometry", good, "no odometry (odom <- base_footprint)"};
    c.frame.odom_x = std::numeric_limits<double>::quiet_NaN();
    c.all_skipped = false;
    cases.push_back(c);
  }
  for (const Case& c : cases) {
    const int warned_before = feeder.warningsWith(c.warning);
    const std::vector<ros::Time> bad = feeder.feed(t, 12, c.frame);
    spinFor(c.pause_s);
    // The node goes on: good frames after the bad ones are scanned.
    ok = feeder.feed(t, 3, good);
    ASSERT_TRUE(spinUntil([&] { return feeder.scanned(ok.back()); }, 5.0))
        << c.name << ": no scan after it (the node died or stopped?)";
    for (const ros::Time& s : bad) {
      if (c.all_skipped) {
        EXPECT_FALSE(feeder.scanned(s)) << c.name << ": not skipped";
      } else if (feeder.scanned(s)) {
        EXPECT_NEAR(feeder.scanAt(s).ranges[4], feeder.truth(4), 0.05) << c.name;
      }
    }
    const int warned = feeder.warningsWith(c.warning) - warned_before;
    EXPECT_GE(warned, 1) << c.name << ": no warning containing '" << c.warning << "'";
    EXPECT_LE(warned, 2) << c.name << ": 12 bad messages, " << warned << " warnings (throttled?)";
  }

  // Out of order: an image older than the last one is skipped.
  {
    ros::Time old = ok.front() - ros::Duration(0.02);
    feeder.publish(old, good);
    ok = feeder.feed(t, 3, good);
    ASSERT_TRUE(spinUntil([&] { return feeder.scanned(ok.back()); }, 5.0));
    EXPECT_FALSE(feeder.scanned(old));
    EXPECT_GE(feeder.warningsWith("(out of order): skipped"), 1);
  }
  // Dropped frames: a 2 s gap warns, and that frame is still used.
  {
    t += ros::Duration(2.0);
    ok = feeder.feed(t, 3, good);
    ASSERT_TRUE(spinUntil([&] { return feeder.scanned(ok.back()); }, 5.0));
    EXPECT_TRUE(feeder.scanned(ok.front()));
    EXPECT_GE(feeder.warningsWith("since the previous image (frames dropped?)"), 1);
  }
  // One stray image 100 s old among good ones: skipped, the model kept; an
  // image without a stamp: skipped (tf would take 0 for "the latest").
  {
    feeder.publish(ok.back() - ros::Duration(100.0), good);
    spinFor(0.3);  // one at a time through the camera's stamp synchroniser
    feeder.publish(ros::Time(0), good);
    spinFor(0.3);
    ok = feeder.feed(t, 3, good);
    ASSERT_TRUE(spinUntil([&] { return feeder.scanned(ok.back()); }, 5.0));
    spinFor(0.5);
    EXPECT_GE(feeder.warningsWith("before the previous one (time jumped back?): skipped"), 1);
    EXPECT_EQ(feeder.warningsWith("the model and the tf buffer cleared"), 0);
    EXPECT_GE(feeder.warningsWith("image without a stamp (0): skipped"), 1);
  }
  // The scan after all of it is still right.
  const sensor_msgs::LaserScan& scan = feeder.scanAt(ok.back());
  EXPECT_NEAR(scan.ranges[4], feeder.truth(4), 0.05);
}

// --- hostile.test --------------------------------------------------------------

// The resident memory (kB) of the process whose command line holds `name`
// (rostest runs the node under test on this machine); -1 when none does.
long residentKb(const std::string& name) {
  DIR* proc = opendir("/proc");
  if (proc == nullptr) return -1;
  long kb = -1;
  while (dirent* e = readdir(proc)) {
    if (e->d_name[0] < '0' || e->d_name[0] > '9') continue;
    const std::string dir = std::string("/proc/") + e->d_name;
    std::ifstream cmdline(dir + "/cmdline");
    std::string args((std::istreambuf_iterator<char>(cmdline)), std::istreambuf_iterator<char>());
    std::replace(args.begin(), args.end(), '\0', ' ');
    if (args.find(name) == std::string::npos) continue;
    std::ifstream status(dir + "/status");
    for (std::string line; std::getline(status, line);) {
      if (line.rfind("VmRSS:", 0) == 0) kb = std::stol(line.substr(6));
    }
    break;
  }
  closedir(proc);
  return kb;
}

// Ten times the camera's rate of messages for ~flood_s (60 s), nine bad ones
// in ten: one kind of bad after another, each for an equal share of the time,
// with a good image every tenth message. The node warns of each kind at most
// once per ~warn_period_s, its memory stays flat, and once the flood is over
// its scans are right.
TEST(Hostile, AFloodOfBadMessagesLeavesTheNodeScanningRightWithFlatMemory) {
  ros::NodeHandle pnh("~");
  const double flood_s = pnh.param("flood_s", 60.0);
  const double warn_period_s = pnh.param("warn_period_s", 10.0);
  const double rate_hz = 250.0;  // 10x the 25 Hz camera
  Feeder feeder;
  ros::Time t;
  ASSERT_TRUE(feeder.startScanning(t)) << "no scan";
  Feeder::Frame good;
  std::vector<ros::Time> ok;
  const double nan = std::numeric_limits<double>::quiet_NaN();

  struct Kind {
    const char* name;
    Feeder::Frame frame;
    std::vector<const char*> warnings;  // one of these (the kind's throttle is shared)
    double stamp_ahead_s = 0.0;         // the image (and its tf) from the future
  };
  std::vector<Kind> kinds;
  auto lie = [&](const char* name, std::vector<const char*> warnings,
                 std::function<void(sensor_msgs::Image&, sensor_msgs::CameraInfo&)> f) {
    Kind k{name, good, std::move(warnings)};
    k.frame.lie = std::move(f);
    kinds.push_back(k);
  };
  lie("unsupported encoding", {"unsupported encoding '16UC1'"},
      [](sensor_msgs::Image& i, sensor_msgs::CameraInfo&) { i.encoding = "16UC1"; });
  lie("an encoding that lies (YUYV bytes called rgb8)", {"is less than a", "data holds"},
      [](sensor_msgs::Image& i, sensor_msgs::CameraInfo&) { i.encoding = "rgb8"; });
  lie("a step shorter than a row", {"is less than a", "data holds"},
      [](sensor_msgs::Image& i, sensor_msgs::CameraInfo&) { i.step -= 2; });
  lie("a height the data does not hold (camera_info agrees)", {"is less than a", "data holds"},
      [](sensor_msgs::Image& i, sensor_msgs::CameraInfo& c) { c.height = i.height += 8; });
  lie("an absurd width (camera_info agrees)", {"over the limit", "is less than a", "data holds"},
      [](sensor_msgs::Image& i, sensor_msgs::CameraInfo& c) { c.width = i.width = 0x7fffffffu; });
  lie("camera_info of another size", {"camera_info is"},
      [](sensor_msgs::Image&, sensor_msgs::CameraInfo& c) { c.width += 2; });
  lie("NaN in K", {"camera_info: "},
      [nan](sensor_msgs::Image&, sensor_msgs::CameraInfo& c) { c.K[0] = nan; });
  lie("K all zero", {"camera_info: "},
      [](sensor_msgs::Image&, sensor_msgs::CameraInfo& c) { c.K.fill(0.0); });
  {
    // tf2 drops a NaN transform itself (TF_NAN_INPUT, its own error line); the
    // stamp is then served by interpolation between its good neighbours, or
    // skipped with "no camera pose" / "no odometry": no warning is required.
    Kind k{"NaN odometry and camera tf", good, {}};
    k.frame.odom_x = nan;
    k.frame.camera_x = nan;
    kinds.push_back(k);
  }
  {
    Kind k{"an unknown camera frame", good, {"no camera pose (base_footprint <- nowhere)"}};
    k.frame.frame_id = "nowhere";
    kinds.push_back(k);
  }
  {
    Kind k{"tf from the future", good, {"the tf buffer cleared"}};
    k.frame.tf_ahead_s = 1000.0;
    kinds.push_back(k);
  }
  {
    Kind k{"an image from the future", good, {"the model and the tf buffer cleared"}};
    k.stamp_ahead_s = 1000.0;
    kinds.push_back(k);
  }
  std::vector<int> warned_before;
  for (const Kind& k : kinds) {
    int n = 0;
    for (const char* w : k.warnings) n += feeder.warningsWith(w);
    warned_before.push_back(n);
  }

  const long rss_start_kb = residentKb("__name:=vsonar");
  ASSERT_GT(rss_start_kb, 0) << "vsonar_node's process not found";
  long rss_warm_kb = -1;
  const int scans_before = feeder.scanCount();
  const ros::WallTime start = ros::WallTime::now();
  ros::WallRate rate(rate_hz);
  long sent = 0;
  const double phase_s = flood_s / static_cast<double>(kinds.size());
  for (;; ++sent) {
    const double elapsed = (ros::WallTime::now() - start).toSec();
    if (elapsed >= flood_s || !ros::ok()) break;
    // After the first quarter every kind's memory (the pipelines of both
    // camera sizes, tf's buffer) has been in use: from then on nothing may grow.
    if (rss_warm_kb < 0 && elapsed >= flood_s / 4) rss_warm_kb = residentKb("__name:=vsonar");
    t += ros::Duration(1.0 / rate_hz);
    const Kind& k = kinds[std::min(kinds.size() - 1, static_cast<std::size_t>(elapsed / phase_s))];
    if (sent % 10 == 9) {
      feeder.publish(t, good);
    } else {
      feeder.publish(t + ros::Duration(k.stamp_ahead_s), k.frame);
    }
    ros::spinOnce();
    rate.sleep();
  }
  const long rss_end_kb = residentKb("__name:=vsonar");
  const int scans_during = feeder.scanCount() - scans_before;
  const double sent_hz = sent / flood_s;

  // Good images again: the node scans them, and right.
  ok = feeder.feed(t, 75, good);
  ASSERT_TRUE(spinUntil([&] { return feeder.scanned(ok.back()); }, 10.0))
      << "no scan after the flood (the node died or stopped?)";
  const sensor_msgs::LaserScan& scan = feeder.scanAt(ok.back());
  expectScanLayout(scan, 2.5f);
  EXPECT_NEAR(scan.ranges[4], feeder.truth(4), 0.05) << "the box";
  EXPECT_EQ(scan.ranges[0], std::numeric_limits<float>::infinity()) << "free floor ahead";
  EXPECT_TRUE(std::isnan(scan.ranges[36])) << "behind, unseen";
  spinFor(1.0);  // the last warnings through /rosout

  std::printf(
      "flood: %ld messages in %.0f s (%.0f Hz), %d scans meanwhile; vsonar_node RSS %ld kB at "
      "the start, %ld kB after %.0f s, %ld kB at the end\n",
      sent, flood_s, sent_hz, scans_during, rss_start_kb, rss_warm_kb, flood_s / 4, rss_end_kb);
  RecordProperty("rss_warm_kb", static_cast<int>(rss_warm_kb));
  RecordProperty("rss_end_kb", static_cast<int>(rss_end_kb));
  // A busy machine may slow the publisher down; half the rate is still five
  // times the camera's.
  EXPECT_GT(sent_hz, 0.5 * rate_hz) << "the flood was slower than it should be";
  EXPECT_LE(rss_end_kb - rss_warm_kb, 4096) << "vsonar_node's memory grew under the flood";
  // At most one line a period per throttle: a kind's texts (with those of the
  // kinds that share its throttle) over the whole flood. Unthrottled, each
  // kind would give hundreds.
  const int most = static_cast<int>(std::ceil(flood_s / warn_period_s)) + 1;
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    if (kinds[i].warnings.empty()) continue;
    int n = -warned_before[i];
    for (const char* w : kinds[i].warnings) n += feeder.warningsWith(w);
    std::printf("  %-52s %d warnings\n", kinds[i].name, n);
    EXPECT_GE(n, 1) << kinds[i].name << ": never warned of";
    // A kind's texts all come from one throttle (kinds that share one count
    // each other's lines too, which the bound still holds).
    EXPECT_LE(n, most) << kinds[i].name << ": not throttled";
  }
}

// --- whole_loop.test -----------------------------------------------------------

TEST(WholeLoop, TheLaunchFileDrivesTheSimulatedRobotWithoutCollisions) {
  ros::NodeHandle nh;
  int scans = 0, finite = 0, inf = 0, nan = 0, commands = 0, forward = 0, marker_points = 0;
  int collisions = -1, debug_images = 0, ball_scans = 0;
  double path_m = 0.0;
  ros::Time last_stamp;
  std::optional<Eigen::Vector2d> last_xy;
  ros::Subscriber s1 = nh.subscribe<sensor_msgs::LaserScan>(
      "/scan", 500, [&](const sensor_msgs::LaserScanConstPtr& s) {
        ++scans;
        last_stamp = s->header.stamp;
        for (float r : s->ranges) {
          finite += std::isfinite(r);
          inf += std::isinf(r) && r > 0;
          nan += std::isnan(r);
        }
      });
  ros::Subscriber s2 = nh.subscribe<geometry_msgs::Twist>(
      "/cmd_vel", 500, [&](const geometry_msgs::TwistConstPtr& c) {
        ++commands;
        forward += c->linear.x > 0.05;
      });
  ros::Subscriber s3 =
      nh.subscribe<nav_msgs::Odometry>("/odom", 500, [&](const nav_msgs::OdometryConstPtr& o) {
        const Eigen::Vector2d xy(o->pose.pose.position.x, o->pose.pose.position.y);
        if (last_xy) path_m += (xy - *last_xy).norm();
        last_xy = xy;
      });
  ros::Subscriber s4 = nh.subscribe<std_msgs::Int32>(
      "/vsonar_sim/collisions", 500,
      [&](const std_msgs::Int32ConstPtr& c) { collisions = c->data; });
  ros::Subscriber s5 = nh.subscribe<visualization_msgs::MarkerArray>(
      "/vsonar/markers", 5, [&](const visualization_msgs::MarkerArrayConstPtr& m) {
        int n = 0;
        for (const auto& marker : m->markers) n += static_cast<int>(marker.points.size());
        marker_points = std::max(marker_points, n);
      });
  ros::Subscriber s6 = nh.subscribe<sensor_msgs::Image>(
      "/vsonar/debug_image", 2, [&](const sensor_msgs::ImageConstPtr& i) {
        debug_images += i->width > 176 && i->encoding == "rgb8";
      });
  // vsonar_params.yaml asks for scan/ball: the ball alone, not in the avoid set.
  ros::Subscriber s7 = nh.subscribe<sensor_msgs::LaserScan>(
      "/scan/ball", 5, [&](const sensor_msgs::LaserScanConstPtr& s) {
        ball_scans += s->ranges.size() == 72 && s->header.frame_id == "base_footprint";
      });
  ASSERT_TRUE(spinUntil([&] { return scans > 0; }, 40.0)) << "no /scan from vsonar.launch";
  ASSERT_TRUE(ros::Time::isSimTime()) << "vsonar.launch sim:=true runs on the simulation's time";
  const ros::Time start = last_stamp;
  const int scans0 = scans;
  spinFor(20.0);
  // Per simulated second: in lockstep every frame of the 25 Hz camera is
  // scanned however busy the machine is (how fast is for bench/).
  const double rate = (scans - scans0) / (last_stamp - start).toSec();
  std::printf(
      "whole loop: %.1f scans per simulated s, %d commands (%d forward), path %.2f m, "
      "%d collisions\n",
      rate, commands, forward, path_m, collisions);
  EXPECT_GT(rate, 24.0) << "the camera runs at 25 Hz: a frame was not scanned";
  EXPECT_GT(commands, 200);
  EXPECT_GT(forward, commands / 3) << "the wander mostly walks";
  EXPECT_GT(path_m, 1.0) << "the robot should have walked";
  EXPECT_EQ(collisions, 0);
  EXPECT_GT(finite, 0);
  (void)inf;  // the arena's walls are all within range: +inf is tested with one_box.yaml
  EXPECT_GT(nan, 0) << "REP 117: the unseen part of the scan is NaN";
  EXPECT_GT(marker_points, 10);
  EXPECT_GT(debug_images, 0);
  EXPECT_GT(ball_scans, 100) << "the per-type scan scan/ball";
}

// --- replay.test ---------------------------------------------------------------

// What the simulator's sonar loop got and answered, frame by frame (issue 14:
// one loop; vsonar run's replay of the same is tests/run_test.cpp's OneLoop).
struct LoopFrame {
  double t = 0.0;
  std::vector<std::uint8_t> yuyv;
  Eigen::Isometry3d robot_T_camera = Eigen::Isometry3d::Identity();
  Eigen::Vector3d odom{0, 0, 0};  // the odometry sample at t
  sensor_msgs::LaserScan scan;    // the loop's scan, as the node would publish it
  geometry_msgs::Twist command;
};

class Recorder : public vsonar::sim::LoopObserver {
 public:
  explicit Recorder(const vsonar::Config& config) : config_(config) {}
  void onOdometry(double t, double x, double y, double theta) override {
    odom_t_ = t;
    odom_ = Eigen::Vector3d(x, y, theta);
  }
  void onFrame(double t, const vsonar::ImageView& image, const Eigen::Isometry3d& robot_T_camera,
               const vsonar::VisualSonar& sonar) override {
    LoopFrame f;
    f.t = t;
    f.yuyv.assign(image.data, image.data + image.stride_bytes * image.height);
    f.robot_T_camera = robot_T_camera;
    // The ROS node looks odometry up at the image's stamp: the sample there.
    EXPECT_EQ(odom_t_, t) << "odometry at every frame's stamp (motion_hz = vision_hz)";
    f.odom = odom_;
    std::vector<double> ranges;
    sonar.scan(sonar.avoidMask(), ranges);
    vsonar_ros::toLaserScan(ranges, sonar.model().angleIncrementRad(), config_.scan.min_range_m,
                            config_.scan.max_range_m, f.scan);
    f.command = vsonar_ros::toTwist(sonar.command(t));
    frames.push_back(std::move(f));
  }
  std::vector<LoopFrame> frames;

 private:
  vsonar::Config config_;
  double odom_t_ = -1.0;
  Eigen::Vector3d odom_{0, 0, 0};
};

TEST(Replay, TheNodeAnswersAsTheSimulatorsLoopFrameByFrame) {
  ros::NodeHandle nh, pnh("~");
  std::string config_path, table_path;
  pnh.getParam("config", config_path);
  pnh.getParam("table", table_path);
  std::vector<std::string> sets;
  pnh.getParam("sets", sets);  // the same overrides as the node's
  vsonar::Result<vsonar::io::LoadedConfig> loaded = vsonar::io::loadConfig(config_path, sets);
  ASSERT_TRUE(loaded.ok()) << loaded.error();
  const vsonar::Config& config = loaded->config;

  // The simulator's loop: 12 s of the paper's arena with a walker, the head
  // panning, odometry sampled at the frames' stamps (what the node looks up).
  const vsonar::sim::World world = vsonar::sim::defaultWorld(4, 8, 1);
  vsonar::sim::SimOptions options = vsonar::sim::SimOptions::plain();
  options.seconds = 12.0;
  options.seed = 4;
  options.motion_hz = options.vision_hz;
  vsonar::Result<vsonar::ColorTable> table = vsonar::sim::trainOnWorld(config, world, options);
  ASSERT_TRUE(table.ok()) << table.error();
  vsonar::io::TmFile file;
  file.table = *table;
  ASSERT_TRUE(vsonar::io::writeTmFile(table_path, file).ok());  // the node loads it lazily
  auto loop = vsonar::sim::ClosedLoop::create(config, *table, world, options);
  ASSERT_TRUE(loop.ok()) << loop.error();
  Recorder recorder(config);
  (*loop)->setObserver(&recorder);
  while ((*loop)->step()) {
  }
  ASSERT_EQ(recorder.frames.size(), 301u);

  // The node, in lockstep: /clock at the frame's stamp, its tf, camera_info
  // and image; then its cmd_vel and the scan of that stamp.
  ros::Publisher clock_pub = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
  ros::Publisher image_pub = nh.advertise<sensor_msgs::Image>("/camera/image_raw", 10);
  ros::Publisher info_pub = nh.advertise<sensor_msgs::CameraInfo>("/camera/camera_info", 10);
  std::map<std::uint64_t, sensor_msgs::LaserScan> scans;
  std::vector<geometry_msgs::Twist> commands;
  ros::Subscriber scan_sub = nh.subscribe<sensor_msgs::LaserScan>(
      "/scan", 10,
      [&](const sensor_msgs::LaserScanConstPtr& m) { scans[key(m->header.stamp)] = *m; });
  ros::Subscriber cmd_sub = nh.subscribe<geometry_msgs::Twist>(
      "/cmd_vel", 10, [&](const geometry_msgs::TwistConstPtr& m) { commands.push_back(*m); });
  tf2_ros::TransformBroadcaster tf;
  const double t0 = 100.0;  // ROS time 0 is "no time": the recording starts at 100 s
  auto clock = [&](double t) {
    rosgraph_msgs::Clock c;
    c.clock = ros::Time(t0 + t);
    clock_pub.publish(c);
  };
  ASSERT_TRUE(spinUntil(
      [&] {
        clock(0.0);
        return image_pub.getNumSubscribers() > 0 && info_pub.getNumSubscribers() > 0 &&
               cmd_sub.getNumPublishers() > 0 && scan_sub.getNumPublishers() > 0;
      },
      30.0))
      << "vsonar_node did not connect";
  spinUntil([] { return false; }, 0.5);  // both ends of every connection up
  int compared = 0, finite = 0, turning = 0;
  for (const LoopFrame& f : recorder.frames) {
    const ros::Time stamp(t0 + f.t);
    clock(f.t);
    ASSERT_TRUE(spinUntil([&] { return ros::Time::now() == stamp; }, 10.0)) << "no /clock";
    tf.sendTransform(vsonar_ros::toTransformMsg(
        vsonar::sim::worldTRobot(vsonar::sim::makePose(f.odom.x(), f.odom.y(), f.odom.z())), "odom",
        "base_footprint", stamp));
    tf.sendTransform(vsonar_ros::toTransformMsg(vsonar::robotTOptical(f.robot_T_camera),
                                                "base_footprint", "camera_optical_frame", stamp));
    sensor_msgs::Image image;
    image.header.stamp = stamp;
    image.header.frame_id = "camera_optical_frame";
    image.encoding = "yuv422_yuy2";
    image.width = static_cast<std::uint32_t>(config.camera.camera_info.image_width);
    image.height = static_cast<std::uint32_t>(config.camera.camera_info.image_height);
    image.step = 2 * image.width;
    image.data = f.yuyv;
    sensor_msgs::CameraInfo info = vsonar_ros::toCameraInfoMsg(config.camera.camera_info);
    info.header = image.header;
    const std::size_t had = commands.size();
    info_pub.publish(info);
    image_pub.publish(image);
    ASSERT_TRUE(spinUntil([&] { return scans.count(key(stamp)) && commands.size() > had; }, 20.0))
        << "no scan and cmd_vel for the frame at " << f.t << " s";
    const sensor_msgs::LaserScan& got = scans.at(key(stamp));
    ASSERT_EQ(got.ranges.size(), f.scan.ranges.size());
    for (std::size_t k = 0; k < got.ranges.size(); ++k) {
      const float a = got.ranges[k], b = f.scan.ranges[k];
      const bool same = (std::isnan(a) && std::isnan(b)) || a == b || std::abs(a - b) <= 1e-5f;
      ASSERT_TRUE(same) << "frame at " << f.t << " s, slice " << k << ": node " << a << ", loop "
                        << b;
      finite += std::isfinite(b);
    }
    const geometry_msgs::Twist& c = commands[had];
    EXPECT_NEAR(c.linear.x, f.command.linear.x, 1e-9) << "frame at " << f.t << " s";
    EXPECT_NEAR(c.angular.z, f.command.angular.z, 1e-9) << "frame at " << f.t << " s";
    turning += std::abs(f.command.angular.z) > 0.1;
    ++compared;
  }
  EXPECT_EQ(compared, 301);
  EXPECT_GT(finite, 1000) << "a sequence with obstacles in it";
  EXPECT_GT(turning, 5) << "and turns";
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "vsonar_ros_test");
  ros::NodeHandle nh;  // keeps the node up between the tests
  return RUN_ALL_TESTS();
}
