#include "vsonar_ros/bag_input.hpp"

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <tf2/buffer_core.h>
#include <tf2/exceptions.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_msgs/TFMessage.h>

#include <console_bridge/console.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "image_decode.hpp"  // io's PNG / JPEG decoders (compressed images)
#include "vsonar_ros/conversions.hpp"

namespace vsonar_ros {

namespace {

constexpr const char* kImageType = "sensor_msgs/Image";
constexpr const char* kCompressedType = "sensor_msgs/CompressedImage";
constexpr const char* kCameraInfoType = "sensor_msgs/CameraInfo";
constexpr const char* kTfType = "tf2_msgs/TFMessage";

// /camera/image_raw -> /camera/camera_info; /camera/image_raw/compressed -> the same.
std::string siblingCameraInfo(std::string topic) {
  const std::string compressed = "/compressed";
  if (topic.size() > compressed.size() &&
      topic.compare(topic.size() - compressed.size(), compressed.size(), compressed) == 0) {
    topic.resize(topic.size() - compressed.size());
  }
  const std::size_t slash = topic.rfind('/');
  return (slash == std::string::npos ? std::string() : topic.substr(0, slash + 1)) + "camera_info";
}

std::string stampText(const ros::Time& t) {
  char text[40];
  std::snprintf(text, sizeof text, "%u.%09u", t.sec, t.nsec);
  return text;
}

bool isImageType(const std::string& type) { return type == kImageType || type == kCompressedType; }

// A compressed image as a raw one: "jpeg", "png", or image_transport's
// "<encoding>; jpeg compressed <encoding>" / "...; png compressed ...".
vsonar::Result<sensor_msgs::Image> decompress(const sensor_msgs::CompressedImage& msg) {
  std::string format = msg.format;
  std::transform(format.begin(), format.end(), format.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const bool png = format.find("png") != std::string::npos;
  const bool jpeg = format.find("jpeg") != std::string::npos || format.find("jpg") != std::string::npos;
  if (!png && !jpeg) {
    return vsonar::Error{"compressed format '" + msg.format + "' (vsonar reads jpeg and png)"};
  }
  const std::string bytes(msg.data.begin(), msg.data.end());
  vsonar::Result<vsonar::io::RgbImage> rgb = png ? vsonar::io::internal::decodePng(bytes, "image")
                                                 : vsonar::io::internal::decodeJpeg(bytes, "image");
  if (!rgb) return vsonar::Error{rgb.error()};
  sensor_msgs::Image image;
  image.header = msg.header;
  image.encoding = "rgb8";
  image.width = static_cast<std::uint32_t>(rgb->width);
  image.height = static_cast<std::uint32_t>(rgb->height);
  image.step = image.width * 3;
  image.data = std::move(rgb->rgb);
  return image;
}

// The image of a message on the image topic (raw or compressed), or why not.
vsonar::Result<sensor_msgs::Image> imageOf(const rosbag::MessageInstance& m) {
  if (m.getDataType() == kCompressedType) {
    sensor_msgs::CompressedImage::ConstPtr c = m.instantiate<sensor_msgs::CompressedImage>();
    if (!c) return vsonar::Error{"not a sensor_msgs/CompressedImage"};
    return decompress(*c);
  }
  sensor_msgs::Image::ConstPtr image = m.instantiate<sensor_msgs::Image>();
  if (!image) return vsonar::Error{"not a sensor_msgs/Image"};
  return *image;
}

}  // namespace

bool looksLikeBag(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[13] = {};
  in.read(magic, 13);
  return in.gcount() == 13 && std::memcmp(magic, "#ROSBAG V2.0\n", 13) == 0;
}

struct BagSource::State {
  std::string path;
  BagOptions options;
  rosbag::Bag bag;
  std::unique_ptr<rosbag::View> images;
  rosbag::View::iterator next;
  int count = 0, index = 0;
  bool have_t0 = false;
  ros::Time t0;  // the first frame's stamp
  std::optional<vsonar::CameraInfo> camera_info;
  std::string camera_frame;  // the first image's frame_id (or the camera_info's)
  std::vector<std::string> notes;
  std::unique_ptr<tf2::BufferCore> tf;
  bool camera_tf = false, odometry_tf = false;
  BagFramePose pose;
  std::vector<vsonar::io::OdometrySample> odometry;
  std::vector<std::uint8_t> scratch;

  // base_frame <- source at `stamp`, or why not.
  std::optional<Eigen::Isometry3d> lookup(const std::string& target, const std::string& source,
                                          const ros::Time& stamp, std::string& why) const {
    try {
      return tf2::transformToEigen(tf->lookupTransform(target, source, stamp));
    } catch (const tf2::TransformException& e) {
      why = "no tf " + target + " <- " + source + " at " + stampText(stamp) + " (" + e.what() + ")";
    }
    return std::nullopt;
  }
  bool connected(const std::string& target, const std::string& source) const {
    return !source.empty() && tf->canTransform(target, source, ros::Time(0));
  }
};

BagSource::BagSource(std::unique_ptr<State> state) : state_(std::move(state)) {}
BagSource::~BagSource() = default;

vsonar::Result<std::unique_ptr<BagSource>> BagSource::open(const std::string& path,
                                                          const BagOptions& options) {
  auto s = std::make_unique<State>();
  s->path = path;
  s->options = options;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return vsonar::Error{path + ": no such file"};
  try {
    s->bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagUnindexedException&) {
    return vsonar::Error{path + ": the bag has no index (a recording cut off?); `rosbag reindex " +
                         path + "` mends it"};
  } catch (const rosbag::BagException& e) {
    if (looksLikeBag(path)) {
      return vsonar::Error{path + ": a ROS bag that cannot be read (" + std::string(e.what()) +
                           "): cut short? `rosbag reindex` mends a recording that was cut off"};
    }
    return vsonar::Error{path + ": not a ROS bag (" + e.what() + ")"};
  }
  try {
    // The topics: the image topic asked for, or the bag's only one.
    rosbag::View all(s->bag);
    std::set<std::string> image_topics;
    std::string image_type;
    for (const rosbag::ConnectionInfo* c : all.getConnections()) {
      if (isImageType(c->datatype)) image_topics.insert(c->topic);
      if (c->topic == options.image_topic) image_type = c->datatype;
    }
    std::string listed;
    for (const std::string& t : image_topics) listed += (listed.empty() ? "" : ", ") + t;
    if (listed.empty()) listed = "none";
    std::string topic = options.image_topic;
    if (topic.empty()) {
      if (image_topics.size() != 1) {
        return vsonar::Error{path + ": --image-topic is needed (the bag's image topics: " +
                             listed + ")"};
      }
      topic = *image_topics.begin();
    } else if (image_type.empty()) {
      return vsonar::Error{path + ": no topic " + topic + " (the bag's image topics: " + listed +
                           ")"};
    } else if (!isImageType(image_type)) {
      return vsonar::Error{path + ": " + topic + " holds " + image_type +
                           ", not sensor_msgs/Image or sensor_msgs/CompressedImage (the bag's "
                           "image topics: " + listed + ")"};
    }
    s->options.image_topic = topic;
    s->images = std::make_unique<rosbag::View>(s->bag, rosbag::TopicQuery(topic));
    s->count = static_cast<int>(s->images->size());
    s->next = s->images->begin();
    std::string notes_topic = "frames from " + topic + " (" + std::to_string(s->count) + ")";

    // The first frame's stamp is t = 0 (the time it was recorded, if it
    // has none); the first image's frame_id is the camera's frame.
    for (const rosbag::MessageInstance& m : *s->images) {
      vsonar::Result<sensor_msgs::Image> image = imageOf(m);
      if (!s->have_t0) {
        s->t0 = image && !image->header.stamp.isZero() ? image->header.stamp : m.getTime();
        s->have_t0 = true;
      }
      if (!image) continue;
      s->camera_frame = image->header.frame_id;
      break;
    }

    // camera_info: the first message; checked against the images' size when they come.
    const std::string info_topic = options.camera_info_topic.empty()
                                       ? siblingCameraInfo(topic)
                                       : options.camera_info_topic;
    rosbag::View infos(s->bag, rosbag::TopicQuery(info_topic));
    bool info_found = false;
    for (const rosbag::MessageInstance& m : infos) {
      if (!options.use_camera_info) break;
      if (m.getDataType() != kCameraInfoType) {
        return vsonar::Error{path + ": " + info_topic + " holds " + m.getDataType() +
                             ", not sensor_msgs/CameraInfo"};
      }
      sensor_msgs::CameraInfo::ConstPtr info = m.instantiate<sensor_msgs::CameraInfo>();
      if (!info) continue;
      s->camera_info = fromCameraInfoMsg(*info);
      if (s->camera_frame.empty()) s->camera_frame = info->header.frame_id;
      info_found = true;
      break;
    }
    if (!info_found && options.use_camera_info && !options.camera_info_topic.empty()) {
      return vsonar::Error{path + ": no sensor_msgs/CameraInfo on " + info_topic};
    }
    s->notes.push_back(notes_topic + (info_found ? ", camera_info from " + info_topic
                                      : !options.use_camera_info
                                          ? ", the config's camera_info (--camera-info-topic none)"
                                          : ", no " + info_topic + ": the config's camera_info"));

    // tf: every transform of the bag, kept for its whole length.
    rosbag::View tfs(s->bag, rosbag::TopicQuery(std::vector<std::string>{"/tf", "/tf_static"}));
    // (An empty view begins at the end of time and ends at its start.)
    const auto seconds = [](rosbag::View& v) {
      return v.size() == 0 ? 0.0 : (v.getEndTime() - v.getBeginTime()).toSec();
    };
    const double span = std::max(seconds(*s->images), seconds(tfs));
    s->tf = std::make_unique<tf2::BufferCore>(ros::Duration(span + 10.0));
    int tf_messages = 0, refused = 0;
    // child frame -> the stamps of its moving transforms (the odometry's samples)
    std::map<std::string, std::set<ros::Time>> moving;
    {
      // tf2 says on the console why it refuses a transform (NaN, no frame,
      // repeated data): counted here and said once, in the notes.
      const console_bridge::LogLevel level = console_bridge::getLogLevel();
      console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
      for (const rosbag::MessageInstance& m : tfs) {
        tf2_msgs::TFMessage::ConstPtr msg = m.instantiate<tf2_msgs::TFMessage>();
        if (!msg) continue;
        const bool is_static = m.getTopic() == "/tf_static";
        for (const geometry_msgs::TransformStamped& t : msg->transforms) {
          if (!s->tf->setTransform(t, "bag", is_static)) {
            ++refused;
          } else if (!is_static) {
            moving[t.child_frame_id].insert(t.header.stamp);
          }
        }
        ++tf_messages;
      }
      console_bridge::setLogLevel(level);
    }
    s->camera_tf = s->connected(options.base_frame, s->camera_frame);
    s->odometry_tf =
        !options.odom_frame.empty() && s->connected(options.odom_frame, options.base_frame);
    if (s->odometry_tf) {
      // The samples: the stamps at which a transform on the chain moved.
      std::vector<std::string> chain;
      s->tf->_chainAsVector(options.odom_frame, ros::Time(0), options.base_frame, ros::Time(0),
                            options.odom_frame, chain);
      std::set<ros::Time> stamps;
      for (const std::string& frame : chain) {
        if (frame == options.odom_frame) continue;
        const auto it = moving.find(frame);
        if (it != moving.end()) stamps.insert(it->second.begin(), it->second.end());
      }
      for (const ros::Time& stamp : stamps) {
        std::string why;
        std::optional<Eigen::Isometry3d> odom_T_robot =
            s->lookup(options.odom_frame, options.base_frame, stamp, why);
        if (!odom_T_robot) continue;  // another part of the chain not known yet at this stamp
        const Eigen::Vector3d p = planarPose(*odom_T_robot);
        vsonar::io::OdometrySample sample;
        sample.line = static_cast<int>(s->odometry.size()) + 1;
        sample.t = (stamp - s->t0).toSec();
        sample.x = p.x();
        sample.y = p.y();
        sample.theta = p.z();
        s->odometry.push_back(sample);
      }
      // A chain of static transforms only: the robot stands where they say.
      if (stamps.empty()) s->odometry_tf = false;
    }
    const std::string camera = s->camera_frame.empty() ? "(no frame_id)" : s->camera_frame;
    s->notes.push_back(
        std::to_string(tf_messages) + " tf messages: " +
        (s->camera_tf ? "camera pose from tf " + options.base_frame + " <- " + camera
                      : "no tf " + options.base_frame + " <- " + camera +
                            " in the bag: the config's camera.pose") +
        (options.odom_frame.empty()
             ? ", no odometry (--odom-frame none)"
             : s->odometry_tf ? ", odometry from tf " + options.odom_frame + " <- " +
                                    options.base_frame + " (" +
                                    std::to_string(s->odometry.size()) + " samples)"
                              : ", no moving tf " + options.odom_frame + " <- " +
                                    options.base_frame + " in the bag: the robot stands still") +
        (refused > 0 ? "; " + std::to_string(refused) + " transforms refused by tf2 (NaN, no frame)"
                     : ""));
  } catch (const rosbag::BagException& e) {
    return vsonar::Error{path + ": " + e.what()};
  } catch (const ros::Exception& e) {  // a message that does not deserialize
    return vsonar::Error{path + ": " + e.what()};
  }
  return std::unique_ptr<BagSource>(new BagSource(std::move(s)));
}

vsonar::io::FrameRead BagSource::next(vsonar::io::Frame& frame, std::string& message) {
  State& s = *state_;
  s.pose = BagFramePose{};
  if (s.next == s.images->end()) return vsonar::io::FrameRead::kEnd;
  frame.index = s.index++;
  try {
    const rosbag::MessageInstance m = *s.next;
    ++s.next;  // first: a message that throws is passed, not read again
    const ros::Time received = m.getTime();
    vsonar::Result<sensor_msgs::Image> image = imageOf(m);
    // A frame without a stamp goes at the time the bag recorded it.
    const ros::Time stamp = image && !image->header.stamp.isZero() ? image->header.stamp : received;
    frame.t = (stamp - s.t0).toSec();
    frame.name = "frame " + std::to_string(frame.index) + " (stamp " + stampText(stamp) + ")";
    if (!image) {
      message = image.error();
      return vsonar::io::FrameRead::kBadFrame;
    }
    if (s.camera_info && (static_cast<int>(image->width) != s.camera_info->image_width ||
                          static_cast<int>(image->height) != s.camera_info->image_height)) {
      message = "the image is " + std::to_string(image->width) + "x" +
                std::to_string(image->height) + " but the camera_info " +
                std::to_string(s.camera_info->image_width) + "x" +
                std::to_string(s.camera_info->image_height);
      return vsonar::io::FrameRead::kBadFrame;
    }
    vsonar::Result<vsonar::ImageView> view = imageView(*image, s.scratch);
    if (!view) {
      message = view.error();
      return vsonar::io::FrameRead::kBadFrame;
    }
    // The frame owns its bytes: the view's rows, without their padding.
    const std::size_t row = static_cast<std::size_t>(view->width) *
                            (view->format == vsonar::PixelFormat::kYuv444 ? 3 : 2);
    std::vector<std::uint8_t> bytes(row * static_cast<std::size_t>(view->height));
    for (int y = 0; y < view->height; ++y) {
      std::memcpy(bytes.data() + row * y, view->data + view->stride_bytes * y, row);
    }
    frame.image = vsonar::io::YuvImage(view->width, view->height, view->format, std::move(bytes));

    const std::string& camera =
        image->header.frame_id.empty() ? s.camera_frame : image->header.frame_id;
    if (s.camera_tf) {
      std::string why;
      if (std::optional<Eigen::Isometry3d> robot_T_optical =
              s.lookup(s.options.base_frame, camera, stamp, why)) {
        s.pose.robot_T_camera = cameraFromOptical(*robot_T_optical);
      } else {
        s.pose.no_camera_pose = why;
      }
    }
  } catch (const rosbag::BagException& e) {
    // The bag's data ends early (cut off after its index was written): the end.
    message = s.path + ": " + e.what() + " after " + std::to_string(frame.index) + " frames";
    s.next = s.images->end();
    return vsonar::io::FrameRead::kEnd;
  } catch (const ros::Exception& e) {  // an image message that does not deserialize
    message = e.what();
    return vsonar::io::FrameRead::kBadFrame;
  }
  return vsonar::io::FrameRead::kFrame;
}

int BagSource::frameCount() const { return state_->count; }
std::string BagSource::description() const {
  return "bag " + state_->path + " (" + state_->options.image_topic + ")";
}
const std::optional<vsonar::CameraInfo>& BagSource::cameraInfo() const {
  return state_->camera_info;
}
const std::vector<std::string>& BagSource::notes() const { return state_->notes; }
bool BagSource::hasCameraTf() const { return state_->camera_tf; }
bool BagSource::hasOdometryTf() const { return state_->odometry_tf; }
const BagFramePose& BagSource::pose() const { return state_->pose; }
const std::vector<vsonar::io::OdometrySample>& BagSource::odometry() const {
  return state_->odometry;
}
std::string BagSource::odometryName() const {
  return std::filesystem::path(state_->path).filename().string() + " tf " +
         state_->options.odom_frame + " <- " + state_->options.base_frame;
}

}  // namespace vsonar_ros
