#include "vsonar_ros/conversions.hpp"

#include <tf2/utils.h>
#include <tf2_eigen/tf2_eigen.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>

#include "vsonar/camera.hpp"

namespace vsonar_ros {

namespace {

constexpr const char* kUyvy = "yuv422";
constexpr const char* kYuyv = "yuv422_yuy2";

std::string sizeText(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

vsonar::RosMatrix matrix(int rows, int cols, const double* data) {
  vsonar::RosMatrix m;
  m.rows = rows;
  m.cols = cols;
  m.data.assign(data, data + rows * cols);
  return m;
}

}  // namespace

bool isSupportedEncoding(const std::string& encoding) {
  return encoding == kUyvy || encoding == kYuyv || encoding == "rgb8" || encoding == "bgr8";
}

vsonar::Result<vsonar::ImageView> imageView(const sensor_msgs::Image& image,
                                            std::vector<std::uint8_t>& scratch) {
  if (!isSupportedEncoding(image.encoding)) {
    return vsonar::Error{"unsupported encoding '" + image.encoding +
                         "' (vsonar reads yuv422, yuv422_yuy2, rgb8 and bgr8)"};
  }
  if (image.width == 0 || image.height == 0) {
    return vsonar::Error{"empty image (" + std::to_string(image.width) + "x" +
                         std::to_string(image.height) + ")"};
  }
  // Before any buffer is sized by it: one huge image must not leave the node
  // holding its converted copy for ever.
  if (const std::string p = vsonar::imageSizeProblem(image.width, image.height); !p.empty()) {
    return vsonar::Error{p};
  }
  const int w = static_cast<int>(image.width), h = static_cast<int>(image.height);
  const bool yuv = image.encoding == kUyvy || image.encoding == kYuyv;
  const std::size_t min_step = static_cast<std::size_t>(w) * (yuv ? 2 : 3);
  if (image.step < min_step) {
    return vsonar::Error{"step " + std::to_string(image.step) + " bytes is less than a " +
                         image.encoding + " row of " + std::to_string(w) + " pixels (" +
                         std::to_string(min_step) + " bytes)"};
  }
  if (image.data.size() < static_cast<std::size_t>(image.step) * static_cast<std::size_t>(h)) {
    return vsonar::Error{"data holds " + std::to_string(image.data.size()) + " bytes, " +
                         sizeText(w, h) + " with step " + std::to_string(image.step) + " needs " +
                         std::to_string(static_cast<std::size_t>(image.step) * h)};
  }
  if (yuv && w % 2 != 0) {
    return vsonar::Error{image.encoding + " needs an even width, got " + std::to_string(w)};
  }
  vsonar::ImageView view;
  view.width = w;
  view.height = h;
  if (yuv) {
    view.data = image.data.data();
    view.stride_bytes = static_cast<std::ptrdiff_t>(image.step);
    view.format = image.encoding == kYuyv ? vsonar::PixelFormat::kYuyv : vsonar::PixelFormat::kUyvy;
  } else {
    const bool bgr = image.encoding == "bgr8";
    scratch.resize(static_cast<std::size_t>(w) * h * 3);
    for (int y = 0; y < h; ++y) {
      const std::uint8_t* in = image.data.data() + static_cast<std::size_t>(image.step) * y;
      std::uint8_t* out = scratch.data() + static_cast<std::size_t>(w) * 3 * y;
      for (int x = 0; x < w; ++x, in += 3, out += 3) {
        const vsonar::Yuv p =
            bgr ? vsonar::rgbToYuv(in[2], in[1], in[0]) : vsonar::rgbToYuv(in[0], in[1], in[2]);
        out[0] = p.y;
        out[1] = p.u;
        out[2] = p.v;
      }
    }
    view.data = scratch.data();
    view.stride_bytes = static_cast<std::ptrdiff_t>(w) * 3;
    view.format = vsonar::PixelFormat::kYuv444;
  }
  if (vsonar::Status s = vsonar::validate(view); !s) return vsonar::Error{s.error()};
  return view;
}

void toRgb(const vsonar::ImageView& view, std::vector<std::uint8_t>& rgb) {
  rgb.resize(static_cast<std::size_t>(view.width) * view.height * 3);
  std::uint8_t* out = rgb.data();
  for (int y = 0; y < view.height; ++y) {
    for (int x = 0; x < view.width; ++x, out += 3) {
      vsonar::yuvToRgb(vsonar::pixelAt(view, x, y), out[0], out[1], out[2]);
    }
  }
}

vsonar::Status fromRgb(const std::vector<std::uint8_t>& rgb, int width, int height,
                       const std::string& encoding, sensor_msgs::Image& out) {
  if (!isSupportedEncoding(encoding)) {
    return vsonar::Error{"unsupported encoding '" + encoding +
                         "' (yuv422, yuv422_yuy2, rgb8 or bgr8)"};
  }
  if (rgb.size() != static_cast<std::size_t>(width) * height * 3) {
    return vsonar::Error{"an RGB buffer of " + std::to_string(rgb.size()) + " bytes is not " +
                         sizeText(width, height)};
  }
  const bool yuv = encoding == kUyvy || encoding == kYuyv;
  if (yuv && width % 2 != 0) return vsonar::Error{encoding + " needs an even width"};
  out.encoding = encoding;
  out.width = static_cast<std::uint32_t>(width);
  out.height = static_cast<std::uint32_t>(height);
  out.is_bigendian = 0;
  out.step = static_cast<std::uint32_t>(width * (yuv ? 2 : 3));
  out.data.resize(static_cast<std::size_t>(out.step) * height);
  if (encoding == "rgb8") {
    out.data.assign(rgb.begin(), rgb.end());
  } else if (encoding == "bgr8") {
    for (std::size_t i = 0; i < rgb.size(); i += 3) {
      out.data[i] = rgb[i + 2];
      out.data[i + 1] = rgb[i + 1];
      out.data[i + 2] = rgb[i];
    }
  } else {
    vsonar::rgbToYuv422(rgb.data(), width, height,
                        encoding == kYuyv ? vsonar::PixelFormat::kYuyv : vsonar::PixelFormat::kUyvy,
                        out.data.data());
  }
  return vsonar::okStatus();
}

vsonar::CameraInfo fromCameraInfoMsg(const sensor_msgs::CameraInfo& msg) {
  vsonar::CameraInfo info;
  info.image_width = static_cast<int>(msg.width);
  info.image_height = static_cast<int>(msg.height);
  info.camera_matrix = matrix(3, 3, msg.K.data());
  info.rectification_matrix = matrix(3, 3, msg.R.data());
  info.projection_matrix = matrix(3, 4, msg.P.data());
  // An empty distortion model with no coefficients is a pinhole camera.
  info.distortion_model =
      msg.distortion_model.empty() && msg.D.empty() ? std::string("none") : msg.distortion_model;
  info.distortion_coefficients.rows = 1;
  info.distortion_coefficients.cols = static_cast<int>(msg.D.size());
  info.distortion_coefficients.data = msg.D;
  return info;
}

sensor_msgs::CameraInfo toCameraInfoMsg(const vsonar::CameraInfo& info) {
  sensor_msgs::CameraInfo msg;
  msg.width = static_cast<std::uint32_t>(info.image_width);
  msg.height = static_cast<std::uint32_t>(info.image_height);
  msg.distortion_model = info.distortion_model == "none" ? "plumb_bob" : info.distortion_model;
  msg.D = info.distortion_coefficients.data;
  if (info.distortion_model == "none") msg.D.assign(5, 0.0);
  for (std::size_t i = 0; i < 9 && i < info.camera_matrix.data.size(); ++i)
    msg.K[i] = info.camera_matrix.data[i];
  for (std::size_t i = 0; i < 9 && i < info.rectification_matrix.data.size(); ++i)
    msg.R[i] = info.rectification_matrix.data[i];
  for (std::size_t i = 0; i < 12 && i < info.projection_matrix.data.size(); ++i)
    msg.P[i] = info.projection_matrix.data[i];
  return msg;
}

vsonar::Status checkCameraInfo(const sensor_msgs::CameraInfo& info,
                               const sensor_msgs::Image& image) {
  if (info.width != image.width || info.height != image.height) {
    return vsonar::Error{"camera_info is " +
                         sizeText(static_cast<int>(info.width), static_cast<int>(info.height)) +
                         " but the image is " +
                         sizeText(static_cast<int>(image.width), static_cast<int>(image.height))};
  }
  return vsonar::okStatus();
}

Eigen::Isometry3d cameraFromOptical(const Eigen::Isometry3d& robot_T_optical) {
  // robot_T_optical = robot_T_camera · camera_T_optical, camera_T_optical fixed.
  static const Eigen::Isometry3d optical_T_camera =
      vsonar::robotTOptical(Eigen::Isometry3d::Identity()).inverse();
  return robot_T_optical * optical_T_camera;
}

geometry_msgs::TransformStamped toTransformMsg(const Eigen::Isometry3d& parent_T_child,
                                               const std::string& parent, const std::string& child,
                                               const ros::Time& stamp) {
  geometry_msgs::TransformStamped t = tf2::eigenToTransform(parent_T_child);
  t.header.stamp = stamp;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  return t;
}

Eigen::Vector3d planarPose(const Eigen::Isometry3d& odom_T_robot) {
  const Eigen::Quaterniond q(odom_T_robot.linear());
  return {odom_T_robot.translation().x(), odom_T_robot.translation().y(),
          tf2::getYaw(tf2::toMsg(q))};
}

void toLaserScan(const std::vector<double>& ranges, double angle_increment_rad, double range_min_m,
                 double range_max_m, sensor_msgs::LaserScan& out) {
  out.angle_min = 0.0f;
  out.angle_increment = static_cast<float>(angle_increment_rad);
  out.angle_max =
      static_cast<float>(angle_increment_rad * (ranges.empty() ? 0 : ranges.size() - 1));
  out.time_increment = 0.0f;  // every slice belongs to the image's stamp
  out.scan_time = 0.0f;
  out.range_min = static_cast<float>(range_min_m);
  out.range_max = static_cast<float>(range_max_m);
  out.ranges.resize(ranges.size());
  for (std::size_t k = 0; k < ranges.size(); ++k) out.ranges[k] = static_cast<float>(ranges[k]);
  out.intensities.clear();
}

void toMarkers(const vsonar::RadialModel& model, const vsonar::ObjectOptions& objects,
               double time_s, visualization_msgs::MarkerArray& out) {
  out.markers.resize(static_cast<std::size_t>(model.numTypes()));
  for (int t = 0; t < model.numTypes(); ++t) {
    visualization_msgs::Marker& m = out.markers[static_cast<std::size_t>(t)];
    const vsonar::ObjectRule* rule = t < static_cast<int>(objects.types.size())
                                         ? &objects.types[static_cast<std::size_t>(t)]
                                         : nullptr;
    m.ns = "vsonar/" + (rule ? rule->name : std::to_string(t));
    m.id = t;
    m.type = visualization_msgs::Marker::POINTS;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    m.scale.x = m.scale.y = 0.03;  // points 3 cm wide
    m.color.a = 1.0f;
    if (rule) {
      m.color.r = rule->display_rgb[0] / 255.0f;
      m.color.g = rule->display_rgb[1] / 255.0f;
      m.color.b = rule->display_rgb[2] / 255.0f;
    }
    m.points.clear();
    for (int a = 0; a < model.numAngles(); ++a) {
      const vsonar::ModelPoint p = model.at(a, t);
      if (!model.remembers(p, time_s)) continue;
      geometry_msgs::Point q;
      q.x = p.x_m;
      q.y = p.y_m;
      m.points.push_back(q);
    }
    // rviz refuses an empty POINTS marker: an empty type deletes its marker.
    if (m.points.empty()) m.action = visualization_msgs::Marker::DELETE;
  }
}

geometry_msgs::Twist toTwist(const vsonar::WanderCommand& command) {
  geometry_msgs::Twist t;
  t.linear.x = command.forward_mps;
  t.angular.z = command.turn_rad_s;
  return t;
}

namespace {

vsonar::Status emitParam(XmlRpc::XmlRpcValue& v, YAML::Emitter& out) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      out << static_cast<bool>(v);
      return vsonar::okStatus();
    case XmlRpc::XmlRpcValue::TypeInt:
      out << static_cast<int>(v);
      return vsonar::okStatus();
    case XmlRpc::XmlRpcValue::TypeDouble:
      out << static_cast<double>(v);
      return vsonar::okStatus();
    case XmlRpc::XmlRpcValue::TypeString:
      // Quoted, so that a name like "on" or "1e3" stays a string.
      out << YAML::DoubleQuoted << static_cast<std::string>(v);
      return vsonar::okStatus();
    case XmlRpc::XmlRpcValue::TypeArray:
      out << YAML::Flow << YAML::BeginSeq;
      for (int i = 0; i < v.size(); ++i) {
        if (vsonar::Status s = emitParam(v[i], out); !s) return s;
      }
      out << YAML::EndSeq;
      return vsonar::okStatus();
    default:
      return vsonar::Error{"not a value (a bool, number, string or list)"};
  }
}

}  // namespace

vsonar::Result<std::string> yamlOfParam(const XmlRpc::XmlRpcValue& value) {
  XmlRpc::XmlRpcValue v = value;  // the accessors are not const
  YAML::Emitter out;
  out.SetDoublePrecision(17);  // a double comes back as the same double
  if (vsonar::Status s = emitParam(v, out); !s) return vsonar::Error{s.error()};
  if (!out.good()) return vsonar::Error{"cannot write as YAML: " + out.GetLastError()};
  return std::string(out.c_str());
}

}  // namespace vsonar_ros
