#include "vsonar_ros/sonar_node.hpp"

#include <tf2_eigen/tf2_eigen.h>

#include <stdexcept>

#include "vsonar/io/config_io.hpp"
#include "vsonar/io/image_io.hpp"
#include "vsonar/io/tm_file.hpp"
#include "vsonar/io/vision_io.hpp"
#include "vsonar_ros/conversions.hpp"
#include "vsonar_ros/params.hpp"

namespace vsonar_ros {

vsonar::Result<SonarNodeOptions> readSonarOptions(const ros::NodeHandle& pnh) {
  SonarNodeOptions o;
  pnh.param("base_frame", o.base_frame, o.base_frame);
  pnh.param("odom_frame", o.odom_frame, o.odom_frame);
  pnh.param("tf_timeout_s", o.tf_timeout_s, o.tf_timeout_s);
  pnh.param("publish_cmd_vel", o.publish_cmd_vel, o.publish_cmd_vel);
  pnh.param("cmd_vel_timeout_s", o.cmd_vel_timeout_s, o.cmd_vel_timeout_s);
  pnh.param("max_frame_gap_s", o.max_frame_gap_s, o.max_frame_gap_s);
  pnh.param("max_time_jump_s", o.max_time_jump_s, o.max_time_jump_s);
  pnh.param("warn_period_s", o.warn_period_s, o.warn_period_s);
  pnh.param("type_scans", o.type_scans, o.type_scans);
  if (o.base_frame.empty()) return vsonar::Error{"~base_frame must not be empty"};
  if (!(o.tf_timeout_s >= 0.0)) return vsonar::Error{"~tf_timeout_s must be >= 0"};
  if (!(o.cmd_vel_timeout_s > 0.0)) return vsonar::Error{"~cmd_vel_timeout_s must be > 0"};
  if (!(o.max_frame_gap_s > 0.0)) return vsonar::Error{"~max_frame_gap_s must be > 0"};
  if (!(o.max_time_jump_s > 0.0)) return vsonar::Error{"~max_time_jump_s must be > 0"};
  if (!(o.warn_period_s >= 0.0)) return vsonar::Error{"~warn_period_s must be >= 0"};
  if (vsonar::Status s = readConfigParams(pnh, o.config_path, o.config_sets); !s) {
    return vsonar::Error{s.error()};
  }
  return o;
}

SonarNode::SonarNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), pnh_(pnh), tf_listener_(tf_buffer_), it_(nh) {
  vsonar::Result<SonarNodeOptions> options = readSonarOptions(pnh_);
  if (!options) throw std::runtime_error(options.error());
  options_ = *options;
  vsonar::Result<vsonar::io::LoadedConfig> loaded =
      vsonar::io::loadConfig(options_.config_path, options_.config_sets);
  if (!loaded) throw std::runtime_error(loaded.error());
  config_ = loaded->config;
  avoid_mask_ = vsonar::avoidTypeMask(config_);
  sonar_options_.max_frame_gap_s = options_.max_frame_gap_s;
  for (const std::string& name : options_.type_scans) {
    const int id = vsonar::objectTypeId(config_.objects, name);
    if (id < 0) throw std::runtime_error("~type_scans: '" + name + "' is not an object type");
    type_masks_.push_back(1u << id);
  }
  // The table may not exist yet (the simulator writes the one it trains):
  // then each image tries again until it does.
  std::string error;
  if (!ensureTable(error)) {
    ROS_INFO_STREAM("vsonar: no colour table yet (" << error << "); trying again with each image");
  }

  const int num_angles = config_.scan.numAngles();

  auto connect = [this](const auto&) { updateSubscription(); };
  ros::SubscriberStatusCallback on_sub = connect;
  image_transport::SubscriberStatusCallback on_image_sub = connect;
  scan_pub_ = nh_.advertise<sensor_msgs::LaserScan>("scan", 5, on_sub, on_sub);
  for (const std::string& name : options_.type_scans) {
    type_pubs_.push_back(nh_.advertise<sensor_msgs::LaserScan>("scan/" + name, 5, on_sub, on_sub));
  }
  markers_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("markers", 2, on_sub, on_sub);
  image_transport::ImageTransport private_it(pnh_);
  debug_pub_ = private_it.advertise("debug_image", 2, on_image_sub, on_image_sub);
  if (options_.publish_cmd_vel) {
    cmd_pub_ = nh_.advertise<geometry_msgs::Twist>("cmd_vel", 5);
    watchdog_ = nh_.createTimer(ros::Duration(options_.cmd_vel_timeout_s / 2),
                                &SonarNode::onWatchdog, this);
  }
  updateSubscription();
  ROS_INFO_STREAM(
      "vsonar: " << (options_.config_path.empty() ? "default config" : options_.config_path) << " ("
                 << options_.config_sets.size() << " overrides), " << num_angles
                 << " slices, avoid set of " << config_.behavior.avoid_types.size() << " types"
                 << (options_.publish_cmd_vel ? ", publishing cmd_vel" : ""));
}

bool SonarNode::wanted() const {
  if (options_.publish_cmd_vel) return true;
  if (scan_pub_.getNumSubscribers() > 0 || markers_pub_.getNumSubscribers() > 0 ||
      debug_pub_.getNumSubscribers() > 0)
    return true;
  for (const ros::Publisher& p : type_pubs_) {
    if (p.getNumSubscribers() > 0) return true;
  }
  return false;
}

void SonarNode::updateSubscription() {
  // Not mutex_: shutting the subscriber down waits for a running onImage.
  std::lock_guard<std::mutex> lock(subscription_mutex_);
  if (wanted() && !camera_sub_) {
    camera_sub_ = it_.subscribeCamera("image", 2, &SonarNode::onImage, this);
    resubscribed_ = true;  // a gap while nobody listened is no dropped frame
  } else if (!wanted() && camera_sub_) {
    camera_sub_.shutdown();
  }
}

void SonarNode::warn(const std::string& kind, const std::string& text) {
  Throttle& t = throttles_[kind];
  const ros::WallTime now = ros::WallTime::now();
  if (!t.last.isZero() && (now - t.last).toSec() < options_.warn_period_s) {
    ++t.suppressed;
    return;
  }
  if (t.suppressed > 0) {
    ROS_WARN_STREAM("vsonar: " << text << " (and " << t.suppressed << " more '" << kind
                               << "' warnings in the last " << (now - t.last).toSec() << " s)");
  } else {
    ROS_WARN_STREAM("vsonar: " << text);
  }
  t.last = now;
  t.suppressed = 0;
}

void SonarNode::reportWarnings() {
  for (const vsonar::SonarWarning& w : sonar_->warnings()) warn(vsonar::kindName(w.kind), w.text);
  sonar_->clearWarnings();
}

bool SonarNode::ensureTable(std::string& error) {
  if (table_) return true;
  vsonar::Result<vsonar::ColorTable> table = vsonar::io::loadColorTable(config_);
  if (!table) {
    error = table.error();
    return false;
  }
  table_ = std::move(table).value();
  return true;
}

bool SonarNode::ensureSonar(const sensor_msgs::CameraInfo& info, std::string& error) {
  if (sonar_ && info.width == sonar_info_.width && info.height == sonar_info_.height &&
      info.K == sonar_info_.K && info.D == sonar_info_.D &&
      info.distortion_model == sonar_info_.distortion_model)
    return true;
  const vsonar::CameraInfo camera = fromCameraInfoMsg(info);
  if (sonar_) {
    // A new camera: a new pipeline, the same memory.
    if (vsonar::Status s = sonar_->setCameraInfo(camera); !s) {
      error = "camera_info: " + s.error();
      return false;
    }
  } else {
    vsonar::Config config = config_;
    config.camera.camera_info = camera;
    if (vsonar::Status s = vsonar::validate(config); !s) {
      error = "camera_info: " + s.error();
      return false;
    }
    vsonar::Result<vsonar::VisualSonar> created =
        vsonar::VisualSonar::create(config, *table_, sonar_options_);
    if (!created) {
      error = "camera_info: " + created.error();
      return false;
    }
    sonar_.emplace(std::move(created).value());
  }
  // Said when the camera changes, not when the loop starts afresh (a time jump).
  if (info.width != sonar_info_.width || info.height != sonar_info_.height ||
      info.K != sonar_info_.K || info.D != sonar_info_.D) {
    ROS_INFO_STREAM("vsonar: camera " << info.width << "x" << info.height << ", "
                                      << camera.distortion_model);
  }
  sonar_info_ = info;
  return true;
}

std::optional<Eigen::Isometry3d> SonarNode::lookup(const std::string& target,
                                                   const std::string& source,
                                                   const ros::Time& stamp, std::string& error,
                                                   bool& tf_cleared) {
  // The wait is on the wall clock: it is for the transforms' messages to
  // arrive, and tf2's own timeout sleeps in ROS time, which under /use_sim_time
  // with a simulator in lockstep stands still until this image is scanned.
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(options_.tf_timeout_s);
  while (!tf_buffer_.canTransform(target, source, stamp) && ros::WallTime::now() < end &&
         ros::ok()) {
    ros::WallDuration(0.001).sleep();
  }
  try {
    const geometry_msgs::TransformStamped t = tf_buffer_.lookupTransform(target, source, stamp);
    return tf2::transformToEigen(t);
  } catch (const tf2::TransformException& e) {
    error = e.what();
  }
  // tf newer than this image by more than the buffer keeps (a transform from
  // the future, a clock that jumped back): tf2 now drops every older transform
  // that comes (TF_OLD_DATA) and would for as long as the jump. Start afresh,
  // as tf2_ros does when ROS time jumps back (static transforms stay).
  try {
    const ros::Time latest = tf_buffer_.lookupTransform(target, source, ros::Time(0)).header.stamp;
    if (latest - stamp > tf_buffer_.getCacheLength()) {
      error = "the newest transform is " + std::to_string((latest - stamp).toSec()) +
              " s after the image (a time jump?): the tf buffer cleared";
      tf_buffer_.clear();
      tf_cleared = true;
    }
  } catch (const tf2::TransformException&) {
  }
  return std::nullopt;
}

void SonarNode::onImage(const sensor_msgs::ImageConstPtr& image,
                        const sensor_msgs::CameraInfoConstPtr& info) {
  std::lock_guard<std::mutex> lock(mutex_);
  const ros::Time stamp = image->header.stamp;
  const double t = stamp.toSec();
  std::string error;
  if (stamp.isZero()) {  // tf would read time 0 as "the latest": no pose of its own
    warn("no stamp", "image without a stamp (0): skipped");
    return;
  }
  if (!ensureTable(error)) {
    warn("table", error + ": image skipped");
    return;
  }
  if (vsonar::Status s = checkCameraInfo(*info, *image); !s) {
    warn("camera_info size", s.error() + ": image skipped");
    return;
  }
  // The image before the camera_info: a broken image must not remake the pipeline.
  vsonar::Result<vsonar::ImageView> view = imageView(*image, scratch_);
  if (!view) {
    // An encoding vsonar does not read, or one whose size, step and data disagree.
    warn(isSupportedEncoding(image->encoding) ? "image layout" : "encoding",
         "image: " + view.error() + ": skipped");
    return;
  }
  if (!ensureSonar(*info, error)) {
    warn("camera_info", error + ": image skipped");
    return;
  }
  // Time went back (a bag looped, a simulator restarted, the previous image
  // stamped in the future): what the model holds belongs to another time. Two
  // images in a row that agree on it (the second after the first) start the
  // loop afresh; one stray old stamp is only out of order.
  if (sonar_->hasFrame() && t < sonar_->time() - options_.max_time_jump_s) {
    if (!(jump_candidate_s_ < t)) {
      jump_candidate_s_ = t;
      warn("time jump?", "image at " + std::to_string(t) + " s is " +
                             std::to_string(sonar_->time() - t) +
                             " s before the previous one (time jumped back?): skipped; if the "
                             "next image is as far back, the model starts afresh");
      return;
    }
    warn("time jump", "image at " + std::to_string(t) + " s is " +
                          std::to_string(sonar_->time() - t) +
                          " s before the previous one, as the one before it (time jumped back): "
                          "the model and the tf buffer cleared");
    sonar_.reset();
    tf_buffer_.clear();
    last_frame_time_ = ros::Time::now();  // the watchdog counts from here
    if (!ensureSonar(*info, error)) {  // a new loop, the same camera
      warn("camera_info", error + ": image skipped");
      return;
    }
  }
  jump_candidate_s_ = std::numeric_limits<double>::quiet_NaN();
  if (sonar_->hasFrame() && !(t > sonar_->time())) {  // before its tf: the sonar says why
    sonar_->addFrameWithoutVision(t);
    reportWarnings();
    return;
  }
  const std::string& camera_frame =
      image->header.frame_id.empty() ? info->header.frame_id : image->header.frame_id;
  bool tf_cleared = false;
  const std::optional<Eigen::Isometry3d> robot_T_optical =
      lookup(options_.base_frame, camera_frame, stamp, error, tf_cleared);
  if (!robot_T_optical) {
    warn(tf_cleared ? "tf jump" : "tf " + camera_frame, "no camera pose (" + options_.base_frame + " <- " + camera_frame +
                                   ") at " + std::to_string(t) + " s: " + error +
                                   ": image skipped");
    return;
  }
  if (!options_.odom_frame.empty()) {
    const std::optional<Eigen::Isometry3d> odom_T_robot =
        lookup(options_.odom_frame, options_.base_frame, stamp, error, tf_cleared);
    if (!odom_T_robot) {
      warn(tf_cleared ? "tf jump" : "odometry tf", "no odometry (" + options_.odom_frame + " <- " + options_.base_frame +
                              ") at " + std::to_string(t) + " s: " + error + ": image skipped");
      return;
    }
    const Eigen::Vector3d p = planarPose(*odom_T_robot);
    sonar_->addOdometry(t, p.x(), p.y(), p.z());
  }
  if (resubscribed_) sonar_->expectGap();  // nobody listened meanwhile: no dropped frame
  // The loop: motion update to this stamp, vision, vision update, behaviour.
  const bool used = sonar_->addFrame(t, *view, cameraFromOptical(*robot_T_optical));
  reportWarnings();
  if (!used) return;
  resubscribed_ = false;
  last_frame_time_ = ros::Time::now();
  std_msgs::Header header;
  header.stamp = stamp;
  header.frame_id = options_.base_frame;
  publish(header, *view, camera_frame);
}

void SonarNode::publish(const std_msgs::Header& header, const vsonar::ImageView& view,
                        const std::string& camera_frame) {
  const vsonar::VisualSonar& sonar = *sonar_;
  const double inc = sonar.model().angleIncrementRad();
  // The command first: it is what the robot waits for (and a simulator in
  // lockstep goes on when the scan arrives).
  if (options_.publish_cmd_vel) {
    const double now = ros::Time::now().toSec(), age = now - sonar.time();
    if (config_.behavior.stale_stop_s > 0 && age > config_.behavior.stale_stop_s) {
      warn("stale", "the image is " + std::to_string(age) +
                        " s older than ROS time (behavior.stale_stop_s " +
                        std::to_string(config_.behavior.stale_stop_s) +
                        "): the robot stands still; are the camera's stamps on this clock?");
    }
    cmd_pub_.publish(toTwist(sonar.command(now)));
    moving_ = true;
  }
  if (scan_pub_.getNumSubscribers() > 0) {
    sonar.scan(avoid_mask_, ranges_);
    toLaserScan(ranges_, inc, config_.scan.min_range_m, config_.scan.max_range_m, scan_msg_);
    scan_msg_.header = header;
    scan_pub_.publish(scan_msg_);
  }
  for (std::size_t i = 0; i < type_pubs_.size(); ++i) {
    if (type_pubs_[i].getNumSubscribers() == 0) continue;
    sonar.scan(type_masks_[i], ranges_);
    toLaserScan(ranges_, inc, config_.scan.min_range_m, config_.scan.max_range_m, scan_msg_);
    scan_msg_.header = header;
    type_pubs_[i].publish(scan_msg_);
  }
  if (markers_pub_.getNumSubscribers() > 0) {
    toMarkers(sonar.model(), config_.objects, sonar.time(), markers_msg_);
    for (visualization_msgs::Marker& m : markers_msg_.markers) m.header = header;
    markers_pub_.publish(markers_msg_);
  }
  if (debug_pub_.getNumSubscribers() > 0 && sonar.lastFrameHadVision()) {
    vsonar::io::RgbImage rgb;
    rgb.width = view.width;
    rgb.height = view.height;
    toRgb(view, rgb.rgb);
    const vsonar::io::RgbImage overlay =
        vsonar::io::drawOverlay(rgb, sonar.pipeline().geometry(), sonar.vision(),
                                config_.objects, vsonar::io::overlayScale(view.width));
    sensor_msgs::Image msg;
    msg.header = header;
    msg.header.frame_id = camera_frame;  // an image of the camera, not of the robot
    if (fromRgb(overlay.rgb, overlay.width, overlay.height, "rgb8", msg)) debug_pub_.publish(msg);
  }
}

void SonarNode::onWatchdog(const ros::TimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!moving_) return;
  // ROS time: the wall clock on a robot, the simulation's under /use_sim_time.
  const double idle = (ros::Time::now() - last_frame_time_).toSec();
  if (idle < options_.cmd_vel_timeout_s) return;
  cmd_pub_.publish(geometry_msgs::Twist());
  moving_ = false;
  warn("watchdog", "no usable image for " + std::to_string(idle) + " s: cmd_vel set to zero");
}

}  // namespace vsonar_ros
