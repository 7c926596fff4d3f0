#include "vsonar_ros/bag_input.hpp"

#include <console_bridge/console.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <tf2/buffer_core.h>
#include <tf2/exceptions.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <cstdint>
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
// Unreadable messages in a row after which the bag is taken to end there.
constexpr int kMaxUnreadableInARow = 25;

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

// tf1's "/odom" is tf2's "odom" (tf2 strips the slash when it stores a transform).
std::string frameId(const std::string& id) {
  return !id.empty() && id.front() == '/' ? id.substr(1) : id;
}

std::string stampText(const ros::Time& t) {
  char text[40];
  std::snprintf(text, sizeof text, "%u.%09u", t.sec, t.nsec);
  return text;
}

// b - a in seconds, as ros::Duration::toSec() gives it, without its 32-bit
// range: stamps of one bag may lie further apart than 68 years.
double secondsBetween(const ros::Time& a, const ros::Time& b) {
  const std::int64_t ns =
      static_cast<std::int64_t>(b.toNSec()) - static_cast<std::int64_t>(a.toNSec());
  std::int64_t sec = ns / 1000000000, nsec = ns % 1000000000;
  if (nsec < 0) {
    nsec += 1000000000;
    --sec;
  }
  return static_cast<double>(sec) + 1e-9 * static_cast<double>(nsec);
}

bool isImageType(const std::string& type) { return type == kImageType || type == kCompressedType; }

// tf2 and rosbag say on the console why they refuse something (a bad
// transform, a bad header): vsonar says it once, in its own words.
class QuietConsole {
 public:
  QuietConsole() : level_(console_bridge::getLogLevel()) {
    console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  }
  ~QuietConsole() { console_bridge::setLogLevel(level_); }
  QuietConsole(const QuietConsole&) = delete;
  QuietConsole& operator=(const QuietConsole&) = delete;

 private:
  console_bridge::LogLevel level_;
};

// A compressed image as a raw one: "jpeg", "png", or image_transport's
// "<encoding>; jpeg compressed <encoding>" / "...; png compressed ...".
vsonar::Result<sensor_msgs::Image> decompress(const sensor_msgs::CompressedImage& msg) {
  std::string format = msg.format;
  std::transform(format.begin(), format.end(), format.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const bool png = format.find("png") != std::string::npos;
  const bool jpeg =
      format.find("jpeg") != std::string::npos || format.find("jpg") != std::string::npos;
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

// The image of a message on the image topic (raw or compressed), or why not;
// `header` is the message's whenever it deserializes (a JPEG that does not
// decode still has its stamp).
vsonar::Result<sensor_msgs::Image> imageOf(const rosbag::MessageInstance& m,
                                           std::optional<std_msgs::Header>& header) {
  header.reset();
  if (m.getDataType() == kCompressedType) {
    sensor_msgs::CompressedImage::ConstPtr c = m.instantiate<sensor_msgs::CompressedImage>();
    if (!c) return vsonar::Error{"not a sensor_msgs/CompressedImage"};
    header = c->header;
    return decompress(*c);
  }
  sensor_msgs::Image::ConstPtr image = m.instantiate<sensor_msgs::Image>();
  if (!image) return vsonar::Error{"not a sensor_msgs/Image"};
  header = image->header;
  return *image;
}

// The stamp a frame goes at: its header's, or the time the bag recorded it.
ros::Time frameStamp(const std::optional<std_msgs::Header>& header, const rosbag::MessageInstance& m) {
  return header && !header->stamp.isZero() ? header->stamp : m.getTime();
}

// The tf tree as the bag's transforms draw it: each child's parent.
struct TfEdges {
  std::map<std::string, std::string> parent;
  // The frames from `a` up to the root, `a` first.
  std::vector<std::string> up(const std::string& a) const {
    std::vector<std::string> path{a};
    std::set<std::string> seen{a};
    for (auto it = parent.find(a); it != parent.end(); it = parent.find(it->second)) {
      if (!seen.insert(it->second).second) break;  // a cycle: tf2 refuses to look it up
      path.push_back(it->second);
    }
    return path;
  }
  // The edges (named by their child) on the way between a and b, if they join.
  std::set<std::string> between(const std::string& a, const std::string& b) const {
    const std::vector<std::string> ua = up(a), ub = up(b);
    const std::set<std::string> in_b(ub.begin(), ub.end());
    std::set<std::string> edges;
    for (const std::string& f : ua) {
      if (in_b.count(f)) {  // the common ancestor: the edges below it on both sides
        for (const std::string& g : ua) {
          if (g == f) break;
          edges.insert(g);
        }
        for (const std::string& g : ub) {
          if (g == f) break;
          edges.insert(g);
        }
        return edges;
      }
    }
    return {};
  }
};

}  // namespace

bool looksLikeBag(const std::string& path) {
  // Only a file: a FIFO or a camera must not be opened (nor a byte of it read) to look.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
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
  ros::Time t0;  // the first frame's stamp
  std::optional<vsonar::CameraInfo> camera_info;
  std::string camera_frame;  // the first image's frame_id (or the camera_info's)
  std::vector<std::string> notes;
  std::unique_ptr<tf2::BufferCore> tf;
  bool camera_tf = false, odometry_tf = false;
  BagFramePose pose;
  std::vector<vsonar::io::OdometrySample> odometry;
  std::vector<std::uint8_t> scratch;
  int unreadable_in_a_row = 0;
  std::optional<double> last_t;  // the last frame's t

  // target <- source at `stamp`, or why not.
  std::optional<Eigen::Isometry3d> lookup(const std::string& target, const std::string& source,
                                          const ros::Time& stamp, std::string& why) const {
    try {
      return tf2::transformToEigen(tf->lookupTransform(target, source, stamp));
    } catch (const std::exception& e) {  // tf2's, and ros::Time's range
      why = "no tf " + target + " <- " + source + " at " + stampText(stamp) + " (" + e.what() + ")";
    }
    return std::nullopt;
  }
  bool connected(const std::string& target, const std::string& source) const {
    return !source.empty() && !target.empty() && tf->canTransform(target, source, ros::Time(0));
  }
};

BagSource::BagSource(std::unique_ptr<State> state) : state_(std::move(state)) {}
BagSource::~BagSource() = default;

vsonar::Result<std::unique_ptr<BagSource>> BagSource::open(const std::string& path,
                                                          const BagOptions& options) {
  auto s = std::make_unique<State>();
  s->path = path;
  s->options = options;
  s->options.base_frame = frameId(options.base_frame);
  s->options.odom_frame = frameId(options.odom_frame);
  const std::string& base = s->options.base_frame;
  const std::string& odom = s->options.odom_frame;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return vsonar::Error{path + ": no such file"};
  const QuietConsole quiet;
  try {
    s->bag.open(path, rosbag::bagmode::Read);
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
    std::map<std::string, std::string> tf_types;  // /tf, /tf_static: what they hold
    for (const rosbag::ConnectionInfo* c : all.getConnections()) {
      if (isImageType(c->datatype)) image_topics.insert(c->topic);
      if (c->topic == options.image_topic) image_type = c->datatype;
      if (c->topic == "/tf" || c->topic == "/tf_static") tf_types[c->topic] = c->datatype;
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

    // The first frame's stamp is t = 0 (the time it was recorded, if it
    // has none); the first image's frame_id is the camera's frame.
    int tried = 0;
    for (const rosbag::MessageInstance& m : *s->images) {
      if (tried++ == kMaxUnreadableInARow) break;
      std::optional<std_msgs::Header> header;
      try {
        (void)imageOf(m, header);
      } catch (const std::exception&) {  // unreadable: next() says so
      }
      s->t0 = frameStamp(header, m);
      if (!header) continue;  // a frame without a header goes at its record time
      s->camera_frame = frameId(header->frame_id);
      break;
    }

    // camera_info: the first message; checked against the images' size when they come.
    const std::string info_topic = options.camera_info_topic.empty()
                                       ? siblingCameraInfo(topic)
                                       : options.camera_info_topic;
    std::string info_note;
    if (!options.use_camera_info) {
      info_note = "the config's camera_info (--camera-info-topic none)";
    } else {
      rosbag::View infos(s->bag, rosbag::TopicQuery(info_topic));
      for (const rosbag::MessageInstance& m : infos) {
        if (m.getDataType() != kCameraInfoType) {
          return vsonar::Error{path + ": " + info_topic + " holds " + m.getDataType() +
                               ", not sensor_msgs/CameraInfo"};
        }
        sensor_msgs::CameraInfo::ConstPtr info = m.instantiate<sensor_msgs::CameraInfo>();
        if (!info) continue;
        if (s->camera_frame.empty()) s->camera_frame = frameId(info->header.frame_id);
        if (std::all_of(info->K.begin(), info->K.end(), [](double k) { return k == 0.0; })) {
          // What a driver without a calibration publishes.
          info_note = info_topic + " is not calibrated (K all 0): the config's camera_info";
        } else {
          s->camera_info = fromCameraInfoMsg(*info);
          info_note = "camera_info from " + info_topic;
        }
        break;
      }
      if (info_note.empty()) {
        if (!options.camera_info_topic.empty()) {
          return vsonar::Error{path + ": no sensor_msgs/CameraInfo on " + info_topic};
        }
        info_note = "no " + info_topic + ": the config's camera_info";
      }
    }
    s->notes.push_back("frames from " + topic + " (" + std::to_string(s->count) + "), " +
                       info_note);

    // tf: the tree first (which edges join base and the camera, odom and
    // base), then the transforms of those edges only, for the whole bag: a
    // bag's other links at 100 Hz would cost memory for nothing.
    std::vector<std::string> tf_topics;
    std::string tf_note;
    for (const auto& [t, type] : tf_types) {
      if (type == kTfType) {
        tf_topics.push_back(t);
      } else {
        tf_note += "; " + t + " holds " + type + ", not " + kTfType + ": not read";
      }
    }
    rosbag::View tfs(s->bag, rosbag::TopicQuery(tf_topics));
    TfEdges edges;
    for (const rosbag::MessageInstance& m : tfs) {
      tf2_msgs::TFMessage::ConstPtr msg = m.instantiate<tf2_msgs::TFMessage>();
      if (!msg) continue;
      for (const geometry_msgs::TransformStamped& t : msg->transforms) {
        const std::string child = frameId(t.child_frame_id), parent = frameId(t.header.frame_id);
        if (!child.empty() && !parent.empty() && child != parent) edges.parent.emplace(child, parent);
      }
    }
    const std::set<std::string> camera_edges = edges.between(base, s->camera_frame);
    const std::set<std::string> odometry_edges =
        odom.empty() ? std::set<std::string>{} : edges.between(odom, base);
    // Kept as long as the bag and then some: transforms are pruned by their
    // stamps, and one stamped in the future must not drop all before it.
    s->tf = std::make_unique<tf2::BufferCore>(ros::Duration(1e9));
    std::set<ros::Time> moved;  // the stamps at which the odometry's chain moved
    int kept = 0, refused = 0;
    for (const rosbag::MessageInstance& m : tfs) {
      tf2_msgs::TFMessage::ConstPtr msg = m.instantiate<tf2_msgs::TFMessage>();
      if (!msg) continue;
      const bool is_static = m.getTopic() == "/tf_static";
      for (const geometry_msgs::TransformStamped& t : msg->transforms) {
        const std::string child = frameId(t.child_frame_id);
        const bool for_odometry = odometry_edges.count(child) > 0;
        if (!for_odometry && camera_edges.count(child) == 0) continue;
        bool set = false;
        try {
          set = s->tf->setTransform(t, "bag", is_static);
        } catch (const std::exception&) {  // a stamp out of ros::Time's range
        }
        if (!set) {
          ++refused;
          continue;
        }
        ++kept;
        if (for_odometry && !is_static) moved.insert(t.header.stamp);
      }
    }
    s->camera_tf = s->connected(base, s->camera_frame);
    s->odometry_tf = !odom.empty() && s->connected(odom, base);
    if (s->odometry_tf) {
      for (const ros::Time& stamp : moved) {
        std::string why;
        std::optional<Eigen::Isometry3d> odom_T_robot = s->lookup(odom, base, stamp, why);
        if (!odom_T_robot) continue;  // another part of the chain not known yet at this stamp
        const Eigen::Vector3d p = planarPose(*odom_T_robot);
        vsonar::io::OdometrySample sample;
        sample.line = static_cast<int>(s->odometry.size()) + 1;
        sample.t = secondsBetween(s->t0, stamp);
        sample.x = p.x();
        sample.y = p.y();
        sample.theta = p.z();
        s->odometry.push_back(sample);
      }
      // A chain of static transforms only: the robot stands where they say.
      if (s->odometry.empty()) s->odometry_tf = false;
    }
    const std::string camera = s->camera_frame.empty() ? "(no frame_id)" : s->camera_frame;
    s->notes.push_back(
        std::to_string(kept) + " transforms of tf: " +
        (s->camera_tf ? "camera pose from tf " + base + " <- " + camera
                      : "no tf " + base + " <- " + camera + " in the bag: the config's camera.pose") +
        (odom.empty() ? ", no odometry (--odom-frame none)"
         : s->odometry_tf
             ? ", odometry from tf " + odom + " <- " + base + " (" +
                   std::to_string(s->odometry.size()) + " samples)"
             : ", no moving tf " + odom + " <- " + base + " in the bag: the robot stands still") +
        (refused > 0 ? "; " + std::to_string(refused) +
                           " transforms refused by tf2 (not finite, no frame id, a repeated "
                           "stamp or one out of range)"
                     : "") +
        tf_note);
  } catch (const std::exception& e) {  // rosbag's, a message that does not deserialize
    return vsonar::Error{path + ": " + e.what()};
  }
  return std::unique_ptr<BagSource>(new BagSource(std::move(s)));
}

vsonar::io::FrameRead BagSource::next(vsonar::io::Frame& frame, std::string& message) {
  State& s = *state_;
  s.pose = BagFramePose{};
  if (s.next == s.images->end()) return vsonar::io::FrameRead::kEnd;
  if (s.unreadable_in_a_row == kMaxUnreadableInARow) {
    // A bag damaged from here on: the stream ends, the frames before it stay.
    message = s.path + ": " + std::to_string(kMaxUnreadableInARow) +
              " messages in a row cannot be read: the stream ends after " +
              std::to_string(s.index) + " frames";
    s.next = s.images->end();
    return vsonar::io::FrameRead::kEnd;
  }
  const QuietConsole quiet;
  frame.index = s.index++;
  // The index gives the message and the time it was recorded; its data is
  // read by instantiate (where a damaged chunk throws).
  const rosbag::MessageInstance m = *s.next;
  ++s.next;
  try {
    std::optional<std_msgs::Header> header;
    vsonar::Result<sensor_msgs::Image> image = imageOf(m, header);
    s.unreadable_in_a_row = 0;
    const ros::Time stamp = frameStamp(header, m);
    frame.t = secondsBetween(s.t0, stamp);
    s.last_t = frame.t;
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
    if (s.camera_tf) {
      const std::string camera =
          image->header.frame_id.empty() ? s.camera_frame : frameId(image->header.frame_id);
      std::string why;
      if (std::optional<Eigen::Isometry3d> robot_T_optical =
              s.lookup(s.options.base_frame, camera, stamp, why)) {
        s.pose.robot_T_camera = cameraFromOptical(*robot_T_optical);
      } else {
        s.pose.no_camera_pose = why;
      }
    }
    return vsonar::io::FrameRead::kFrame;
  } catch (const std::exception& e) {  // rosbag's (a damaged chunk), deserialization's
    // No stamp to be read: just after the frame before (the time it was
    // recorded could lie after the next frame's stamp and push it out of order).
    ++s.unreadable_in_a_row;
    frame.t = s.last_t ? *s.last_t + 1e-6 : secondsBetween(s.t0, m.getTime());
    s.last_t = frame.t;
    frame.name = "frame " + std::to_string(frame.index) + " (unreadable)";
    message = std::string("the message cannot be read (") + e.what() + ")";
    return vsonar::io::FrameRead::kBadFrame;
  }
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
