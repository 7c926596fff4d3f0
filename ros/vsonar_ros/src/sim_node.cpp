#include "vsonar_ros/sim_node.hpp"

#include <nav_msgs/Odometry.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Int32.h>
#include <tf2_eigen/tf2_eigen.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <stdexcept>

#include "vsonar/camera.hpp"
#include "vsonar/io/config_io.hpp"
#include "vsonar/io/tm_file.hpp"
#include "vsonar/sim/arena.hpp"
#include "vsonar/sim/hard_scene.hpp"
#include "vsonar/sim_io/world_io.hpp"
#include "vsonar_ros/conversions.hpp"
#include "vsonar_ros/params.hpp"

namespace vsonar_ros {

namespace {

template <typename T>
T orThrow(vsonar::Result<T> r) {
  if (!r) throw std::runtime_error(r.error());
  return std::move(r).value();
}

void setColor(visualization_msgs::Marker& m, const Eigen::Vector3d& rgb) {
  m.color.r = static_cast<float>(rgb.x() / 255.0);
  m.color.g = static_cast<float>(rgb.y() / 255.0);
  m.color.b = static_cast<float>(rgb.z() / 255.0);
  m.color.a = 0.8f;
}

}  // namespace

vsonar::Result<vsonar::sim::World> makeSimWorld(const SimWorldParams& p,
                                                const vsonar::sim::RobotOptions& robot,
                                                std::vector<std::string>& warnings) {
  warnings.clear();
  if (p.obstacles < 0 || p.obstacles > vsonar::sim::kMaxObstacles) {
    return vsonar::Error{"~obstacles must be 0.." + std::to_string(vsonar::sim::kMaxObstacles) +
                         ", got " + std::to_string(p.obstacles)};
  }
  if (p.moving_robots < 0 || p.moving_robots > vsonar::sim::kMaxMovingRobots) {
    return vsonar::Error{"~moving_robots must be 0.." +
                         std::to_string(vsonar::sim::kMaxMovingRobots) + ", got " +
                         std::to_string(p.moving_robots)};
  }
  if (p.mats < 0 || p.mats > vsonar::sim::kMaxMats) {
    return vsonar::Error{"~mats must be 0.." + std::to_string(vsonar::sim::kMaxMats) + ", got " +
                         std::to_string(p.mats)};
  }
  if (p.world.empty()) {
    return vsonar::sim::defaultWorld(p.seed, p.obstacles, p.moving_robots, p.mats);
  }
  if (p.mats > 0) {
    return vsonar::Error{"~mats is for the paper's arena: ~world " + p.world +
                         " sets its own (clutter.mats, docs/worlds.md)"};
  }
  vsonar::Result<vsonar::io::LoadedWorld> loaded = vsonar::io::loadWorld(p.world, p.seed, robot);
  if (!loaded) return vsonar::Error{loaded.error()};
  warnings = loaded->warnings;
  return std::move(loaded->world);
}

SimNode::SimNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh), it_(nh) {
  std::string config_path, world_path, table_out;
  std::vector<std::string> sets;
  if (vsonar::Status s = readConfigParams(pnh_, config_path, sets); !s) {
    throw std::runtime_error(s.error());
  }
  const vsonar::Config config = orThrow(vsonar::io::loadConfig(config_path, sets)).config;
  int seed = 1, obstacles = vsonar::sim::ArenaOptions{}.obstacles, moving_robots = 0, mats = 0;
  // The hard renderer (area lights, soft shadows, a lagging automatic camera, a
  // light that changes) and a colour table calibrated on other scenes, as
  // `vsonar sim`; "plain" and ~train_on_world give issue 5's simulator.
  std::string render = "hard";
  bool train_on_world = false;
  pnh_.param("render", render, render);
  pnh_.param("train_on_world", train_on_world, train_on_world);
  if (render != "hard" && render != "plain")
    throw std::runtime_error("~render: '" + render + "' is not hard or plain");
  const bool hard = render == "hard";
  vsonar::sim::SimOptions options =
      hard ? vsonar::sim::SimOptions{} : vsonar::sim::SimOptions::plain();
  options.external_drive = true;
  options.seconds = 1e9;
  pnh_.param("world", world_path, world_path);
  pnh_.param("seed", seed, seed);
  pnh_.param("obstacles", obstacles, obstacles);
  pnh_.param("moving_robots", moving_robots, moving_robots);
  pnh_.param("mats", mats, mats);
  pnh_.param("table_out", table_out, table_out);
  pnh_.param("encoding", encoding_, encoding_);
  pnh_.param("rate", rate_, rate_);
  pnh_.param("cmd_vel_timeout_s", cmd_vel_timeout_s_, cmd_vel_timeout_s_);
  pnh_.param("lockstep", lockstep_, lockstep_);
  pnh_.param("lockstep_timeout_s", lockstep_timeout_s_, lockstep_timeout_s_);
  pnh_.param("head_pan_deg", options.robot.head_pan_amplitude_deg,
             options.robot.head_pan_amplitude_deg);
  pnh_.param("head_period_s", options.robot.head_pan_period_s, options.robot.head_pan_period_s);
  pnh_.param("odometry_noise", options.robot.odometry_noise, options.robot.odometry_noise);
  pnh_.param("world_frame", world_frame_, world_frame_);
  pnh_.param("odom_frame", odom_frame_, odom_frame_);
  pnh_.param("base_frame", base_frame_, base_frame_);
  pnh_.param("camera_frame", camera_frame_, camera_frame_);
  pnh_.param("optical_frame", optical_frame_, optical_frame_);
  if (!isSupportedEncoding(encoding_)) {
    throw std::runtime_error("~encoding: '" + encoding_ +
                             "' is not one of yuv422, yuv422_yuy2, rgb8, bgr8");
  }
  if (seed < 0) throw std::runtime_error("~seed must be >= 0");
  if (!(rate_ > 0.0)) throw std::runtime_error("~rate must be > 0");
  if (!(cmd_vel_timeout_s_ > 0.0)) throw std::runtime_error("~cmd_vel_timeout_s must be > 0");
  if (!(lockstep_timeout_s_ > 0.0)) throw std::runtime_error("~lockstep_timeout_s must be > 0");
  // Off simulated time the stamps must stay on the wall clock: the sonar
  // measures how old an image is against it (and stops on old ones).
  if (!ros::Time::isSimTime() && (lockstep_ || rate_ != 1.0)) {
    throw std::runtime_error(
        "~lockstep and a ~rate other than 1 need /use_sim_time (vsonar.launch sim_time:=true): "
        "otherwise the stamps leave the wall clock");
  }
  options.seed = static_cast<unsigned>(seed);
  // The body the config's behaviour plans with is the body that collides.
  if (config.behavior.body_length_m > 0) options.robot.length_m = config.behavior.body_length_m;
  if (config.behavior.body_width_m > 0) options.robot.width_m = config.behavior.body_width_m;

  std::vector<std::string> warnings;
  vsonar::sim::World world = orThrow(makeSimWorld(
      {world_path, options.seed, obstacles, moving_robots, mats}, options.robot, warnings));
  for (const std::string& w : warnings) ROS_WARN_STREAM(world_path << ": " << w);
  if (hard) vsonar::sim::addRandomLighting(world.scene, options.seed * 31u + 7u);
  // The colour table a robot would have been trained with, written before the
  // first frame so that a vsonar node reading it finds it.
  const vsonar::ColorTable table = train_on_world
                                       ? orThrow(vsonar::sim::trainOnWorld(config, world, options))
                                       : orThrow(vsonar::sim::trainOnHardScenes(config, 900001, 8));
  if (!table_out.empty()) {
    vsonar::io::TmFile file;
    file.table = table;
    if (vsonar::Status s = vsonar::io::writeTmFile(table_out, file); !s) {
      throw std::runtime_error("~table_out: " + s.error());
    }
  }
  loop_ = orThrow(vsonar::sim::ClosedLoop::create(config, table, world, options));

  camera_pub_ = it_.advertiseCamera("camera/image_raw", 2);
  odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odom", 10);
  true_scan_pub_ = pnh_.advertise<sensor_msgs::LaserScan>("true_scan", 5);
  markers_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("world_markers", 1, true);
  collisions_pub_ = pnh_.advertise<std_msgs::Int32>("collisions", 5);
  cmd_sub_ = nh_.subscribe("cmd_vel", 5, &SimNode::onCmdVel, this);
  if (lockstep_) scan_sub_ = nh_.subscribe("scan", 5, &SimNode::onScan, this);
  // Under /use_sim_time this node is the clock: ROS time is the simulation's.
  if (ros::Time::isSimTime()) clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);

  // Stamps are the simulated time after the wall clock's now at the start (a
  // date, as a robot's stamps are), with or without /use_sim_time.
  const ros::WallTime wall = ros::WallTime::now();
  start_stamp_ = ros::Time(wall.sec, wall.nsec);
  start_wall_ = wall;
  publishClock();
  // The optical frame on the camera body: fixed.
  static_tf_.sendTransform(toTransformMsg(vsonar::robotTOptical(Eigen::Isometry3d::Identity()),
                                          camera_frame_, optical_frame_, start_stamp_));
  publishOdometry(start_stamp_);
  publishWorldMarkers();
  timer_ = nh_.createWallTimer(ros::WallDuration(0.005), &SimNode::onTimer, this);
  ROS_INFO_STREAM("vsonar sim: " << (world_path.empty() ? "the paper's arena" : world_path)
                                 << (mats > 0 ? " with " + std::to_string(mats) + " mats" : "")
                                 << ", seed " << seed << ", camera " << encoding_ << " "
                                 << loop_->pipeline().camera().width() << "x"
                                 << loop_->pipeline().camera().height()
                                 << (table_out.empty() ? "" : ", colour table in " + table_out)
                                 << (ros::Time::isSimTime() ? ", on simulated time (/clock)" : "")
                                 << (lockstep_ ? ", in lockstep with scan" : ""));
}

void SimNode::onCmdVel(const geometry_msgs::TwistConstPtr& msg) {
  const double v = msg->linear.x, w = msg->angular.z;
  if (!std::isfinite(v) || !std::isfinite(w)) {
    ROS_WARN_THROTTLE(5.0, "vsonar sim: cmd_vel with NaN or inf ignored");
    return;
  }
  loop_->setCommand(v, w);
  last_cmd_s_ = loop_->time();
  have_cmd_ = true;
}

void SimNode::onScan(const sensor_msgs::LaserScanConstPtr& scan) {
  if (!awaiting_ || scan->header.stamp < awaiting_stamp_) return;  // an older frame's
  release();
  advance();  // the next frame now, not at the next tick
}

void SimNode::onTimer(const ros::WallTimerEvent&) { advance(); }

void SimNode::release() {
  awaiting_ = false;
  // The wait is not simulated time: the world never catches up on it.
  start_wall_ += ros::WallTime::now() - awaiting_since_;
}

void SimNode::advance() {
  if (awaiting_) {
    const double waited = (ros::WallTime::now() - awaiting_since_).toSec();
    if (scan_sub_.getNumPublishers() == 0) {
      release();  // nobody scans: nobody to wait for
    } else if (waited > lockstep_timeout_s_) {
      ROS_WARN_STREAM_THROTTLE(5.0, "vsonar sim: no scan of the frame at "
                                        << awaiting_stamp_.toSec() << " s within " << waited
                                        << " s (skipped by the sonar?): going on");
      release();
    } else {
      return;
    }
  }
  const double target = (ros::WallTime::now() - start_wall_).toSec() * rate_;
  while (loop_->time() < target) {
    // The robot's own watchdog, in simulated seconds: without commands it stops.
    if (have_cmd_ && loop_->time() - last_cmd_s_ > cmd_vel_timeout_s_) {
      loop_->setCommand(0.0, 0.0);
      have_cmd_ = false;
    }
    if (!loop_->step()) break;
    publishClock();
    if (loop_->frames() != frames_published_) {
      frames_published_ = loop_->frames();
      if (publishFrame() && lockstep_ && scan_sub_.getNumPublishers() > 0) {
        awaiting_ = true;
        awaiting_stamp_ = start_stamp_ + ros::Duration(loop_->lastFrameTime());
        awaiting_since_ = ros::WallTime::now();
        return;
      }
    } else {
      publishOdometry(start_stamp_ + ros::Duration(loop_->time()));
    }
  }
}

void SimNode::publishClock() {
  if (!clock_pub_) return;
  rosgraph_msgs::Clock clock;
  clock.clock = start_stamp_ + ros::Duration(loop_->time());
  clock_pub_.publish(clock);
}

void SimNode::publishOdometry(const ros::Time& stamp) {
  if (stamp == last_odom_stamp_) return;  // tf2 refuses a repeated stamp
  last_odom_stamp_ = stamp;
  const Eigen::Isometry3d odom_T_base = vsonar::sim::worldTRobot(loop_->odometryPose());
  const Eigen::Isometry3d world_T_base = vsonar::sim::worldTRobot(loop_->truePose());
  tf_.sendTransform(
      toTransformMsg(world_T_base * odom_T_base.inverse(), world_frame_, odom_frame_, stamp));
  tf_.sendTransform(toTransformMsg(odom_T_base, odom_frame_, base_frame_, stamp));
  nav_msgs::Odometry msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = odom_frame_;
  msg.child_frame_id = base_frame_;
  msg.pose.pose = tf2::toMsg(odom_T_base);
  const vsonar::WanderCommand& c = loop_->command();
  msg.twist.twist = toTwist(c);
  odom_pub_.publish(msg);
}

bool SimNode::publishFrame() {
  const ros::Time stamp = start_stamp_ + ros::Duration(loop_->lastFrameTime());
  // The transforms of the frame first, so that they are there when it arrives.
  publishOdometry(stamp);
  tf_.sendTransform(toTransformMsg(loop_->lastRobotTCamera(), base_frame_, camera_frame_, stamp));
  const vsonar::CameraModel& cam = loop_->pipeline().camera();
  sensor_msgs::ImagePtr image(new sensor_msgs::Image);
  if (vsonar::Status s = fromRgb(loop_->lastRgb(), cam.width(), cam.height(), encoding_, *image);
      !s) {
    ROS_ERROR_STREAM_THROTTLE(5.0, "vsonar sim: " << s.error());
    return false;
  }
  image->header.stamp = stamp;
  image->header.frame_id = optical_frame_;
  sensor_msgs::CameraInfoPtr info(
      new sensor_msgs::CameraInfo(toCameraInfoMsg(loop_->config().camera.camera_info)));
  info->header = image->header;
  camera_pub_.publish(image, info);

  if (true_scan_pub_.getNumSubscribers() > 0) {
    loop_->trueScan(truth_);
    sensor_msgs::LaserScan scan;
    toLaserScan(truth_, loop_->model().angleIncrementRad(), loop_->config().scan.min_range_m,
                loop_->config().scan.max_range_m, scan);
    scan.header.stamp = stamp;
    scan.header.frame_id = base_frame_;
    true_scan_pub_.publish(scan);
  }
  std_msgs::Int32 collisions;
  collisions.data = loop_->collisions();
  collisions_pub_.publish(collisions);
  if (!loop_->world().movers.empty() && frames_published_ % 12 == 0) publishWorldMarkers();
  return true;
}

void SimNode::publishWorldMarkers() {
  const vsonar::sim::Scene& scene = loop_->world().scene;
  visualization_msgs::MarkerArray array;
  int id = 0;
  auto add = [&](int type, const Eigen::Vector3d& centre, double yaw, const Eigen::Vector3d& size,
                 const vsonar::sim::Surface& surface) {
    visualization_msgs::Marker m;
    m.header.frame_id = world_frame_;
    m.header.stamp = ros::Time();
    m.ns = "world";
    m.id = id++;
    m.type = type;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.position.x = centre.x();
    m.pose.position.y = centre.y();
    m.pose.position.z = centre.z();
    m.pose.orientation.z = std::sin(yaw / 2);
    m.pose.orientation.w = std::cos(yaw / 2);
    m.scale.x = size.x();
    m.scale.y = size.y();
    m.scale.z = size.z();
    setColor(m, surface.rgb);
    array.markers.push_back(m);
  };
  for (const vsonar::sim::Box& b : scene.boxes) {
    add(visualization_msgs::Marker::CUBE, {b.centre.x(), b.centre.y(), b.z_min + 0.5 * b.size.z()},
        b.yaw, b.size, b.surface);
  }
  for (const vsonar::sim::Cylinder& c : scene.cylinders) {
    add(visualization_msgs::Marker::CYLINDER, {c.centre.x(), c.centre.y(), 0.5 * c.height}, 0.0,
        {2 * c.radius, 2 * c.radius, c.height}, c.surface);
  }
  for (const vsonar::sim::Sphere& s : scene.spheres) {
    add(visualization_msgs::Marker::SPHERE, s.centre, 0.0, Eigen::Vector3d::Constant(2 * s.radius),
        s.surface);
  }
  markers_pub_.publish(array);
}

}  // namespace vsonar_ros
