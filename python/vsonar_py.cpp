// The Python module `vsonar` (pybind11; numpy at run time): the config, colour
// tables and their training, the vision pipeline and the one sonar loop, on
// numpy images (docs/python.md: the API and its decisions). Errors raise
// vsonar.Error (a RuntimeError) or, for a bad --set style override,
// ValueError, with the one-line messages of the command line.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "vsonar/camera.hpp"
#include "vsonar/color_options.hpp"
#include "vsonar/config.hpp"
#include "vsonar/image.hpp"
#include "vsonar/io/config_io.hpp"
#include "vsonar/io/image_io.hpp"
#include "vsonar/io/run_io.hpp"
#include "vsonar/io/tm_file.hpp"
#include "vsonar/io/vision_io.hpp"
#include "vsonar/labels.hpp"
#include "vsonar/sonar.hpp"
#include "vsonar/training.hpp"
#include "vsonar/vision.hpp"

namespace py = pybind11;

namespace vsonar::python {
namespace {

// vsonar.Error: what the command line reports with exit status 1.
PyObject* g_error = nullptr;

[[noreturn]] void raise(const std::string& message) {
  PyErr_SetString(g_error, message.c_str());
  throw py::error_already_set();
}

template <typename T>
T orRaise(Result<T> r) {
  if (!r) raise(r.error());
  return std::move(*r);
}

void orRaise(const Status& s) {
  if (!s) raise(s.error());
}

// The shipped RoboCup preset: installed beside the module's prefix, else the
// source tree the module was built from.
std::string presetPath() {
  const std::string installed = std::string(VSONAR_INSTALL_CONFIG_DIR) + "/robocup_aibo.yaml";
  std::error_code ec;
  if (std::filesystem::exists(installed, ec)) return installed;
  return std::string(VSONAR_SOURCE_CONFIG_DIR) + "/robocup_aibo.yaml";
}

// --- config -----------------------------------------------------------------

struct RobotConfig {
  Config config;
  std::string path;
};

RobotConfig loadConfig(std::optional<std::string> path, const std::vector<std::string>& set) {
  io::ConfigErrorKind kind = io::ConfigErrorKind::kNone;
  Result<io::LoadedConfig> loaded = io::loadConfig(path ? *path : presetPath(), set, &kind);
  if (!loaded) {
    if (kind == io::ConfigErrorKind::kUsage) throw py::value_error(loaded.error());
    raise(loaded.error());
  }
  return {std::move(loaded->config), std::move(loaded->path)};
}

std::vector<std::string> classNames(const Config& c) {
  std::vector<std::string> names;
  for (const ColorClass& k : c.colors.classes) names.push_back(k.name);
  return names;
}

std::vector<std::string> typeNames(const Config& c) {
  std::vector<std::string> names;
  for (const ObjectRule& t : c.objects.types) names.push_back(t.name);
  return names;
}

// --- images -----------------------------------------------------------------

// A numpy frame as an ImageView on its own bytes, read in place: (H, W, 2) or
// (H, 2W) uint8 is YUYV (or UYVY with format="uyvy"); (H, W, 3) uint8 is RGB,
// each pixel read turned into YUV as PNG and JPEG files are (PixelFormat::kRgb).
// Rows may be padded (a stride larger than the row), pixels must be packed.
// Checked as the pipeline checks a view (validate: even widths for 4:2:2, ...).
ImageView viewOf(const py::array& frame, const std::string& format) {
  if (frame.dtype().kind() != 'u' || frame.itemsize() != 1)
    raise("frame: an array of uint8 is needed, not " + std::string(py::str(frame.dtype())));
  const int nd = static_cast<int>(frame.ndim());
  auto dim = [&](int i) { return static_cast<std::int64_t>(frame.shape(i)); };
  auto stride = [&](int i) { return static_cast<std::int64_t>(frame.strides(i)); };
  ImageView view;
  const bool rgb = nd == 3 && dim(2) == 3;
  const bool packed422 = (nd == 3 && dim(2) == 2) || nd == 2;
  if (!rgb && !packed422)
    raise("frame: shape (H, W, 3) for RGB or (H, W, 2) / (H, 2W) for YUYV is needed");
  const std::int64_t h = dim(0);
  const std::int64_t w = nd == 2 ? dim(1) / 2 : dim(1);
  if (nd == 2 && dim(1) % 2 != 0) raise("frame: a YUYV row of (H, 2W) has an even length");
  if (const std::string why = imageSizeProblem(w, h); !why.empty()) raise("frame: " + why);
  const std::int64_t pixel = rgb ? 3 : 2;
  const bool packed = nd == 2 ? stride(1) == 1 : (stride(2) == 1 && stride(1) == pixel);
  if (!packed || stride(0) < pixel * w)
    raise("frame: pixels must be packed along a row (numpy.ascontiguousarray)");
  const auto* data = static_cast<const std::uint8_t*>(frame.data());
  if (!rgb) {
    if (format != "yuyv" && format != "uyvy" && format != "auto")
      raise("frame: format '" + format + "' for a 2-channel frame: yuyv or uyvy");
    view = ImageView{data, static_cast<int>(w), static_cast<int>(h),
                     static_cast<std::ptrdiff_t>(stride(0)),
                     format == "uyvy" ? PixelFormat::kUyvy : PixelFormat::kYuyv};
  } else {
    if (format != "rgb" && format != "auto")
      raise("frame: format '" + format + "' for a 3-channel frame: rgb");
    view = ImageView{data, static_cast<int>(w), static_cast<int>(h),
                     static_cast<std::ptrdiff_t>(stride(0)), PixelFormat::kRgb};
  }
  if (Status s = validate(view); !s) raise("frame: " + s.error());
  return view;
}

// A frame given as any array-like (an ndarray is used as it is, anything else
// converted once): the array it views stays alive with it.
struct Frame {
  py::array array;
  ImageView view;
};

Frame frameOf(const py::object& frame, const std::string& format) {
  Frame f;
  f.array = py::array::ensure(frame);
  if (!f.array) raise("frame: an array is needed (numpy.ndarray of uint8)");
  f.view = viewOf(f.array, format);
  return f;
}

// robot_T_camera from None (the configured pose), a 4x4 matrix, or a dict /
// pair of xyz (m) and rpy (rad) as the config and poses.jsonl give them.
std::optional<Eigen::Isometry3d> poseOf(const py::object& pose) {
  if (pose.is_none()) return std::nullopt;
  std::array<double, 3> xyz{}, rpy{};
  if (py::isinstance<py::dict>(pose)) {
    const py::dict d = pose.cast<py::dict>();
    if (!d.contains("xyz") || !d.contains("rpy")) raise("pose: a dict needs 'xyz' and 'rpy'");
    xyz = d["xyz"].cast<std::array<double, 3>>();
    rpy = d["rpy"].cast<std::array<double, 3>>();
    return orRaise(poseFromXyzRpy(xyz, rpy));
  }
  if (py::isinstance<py::tuple>(pose) && py::len(pose) == 2) {
    const py::tuple t = pose.cast<py::tuple>();
    xyz = t[0].cast<std::array<double, 3>>();
    rpy = t[1].cast<std::array<double, 3>>();
    return orRaise(poseFromXyzRpy(xyz, rpy));
  }
  const auto m = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(pose);
  if (!m || m.ndim() != 2 || m.shape(0) != 4 || m.shape(1) != 4)
    raise("pose: None, a 4x4 matrix, {'xyz': [..], 'rpy': [..]} or (xyz, rpy)");
  Eigen::Matrix4d t;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) t(r, c) = m.at(r, c);
  if (!t.allFinite()) raise("pose: a value is not finite");
  const Eigen::Matrix3d r = t.topLeftCorner<3, 3>();
  if (!(r.transpose() * r).isApprox(Eigen::Matrix3d::Identity(), 1e-6) ||
      std::abs(r.determinant() - 1.0) > 1e-6 ||
      !t.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1), 1e-12))
    raise("pose: a 4x4 matrix must be rigid (a rotation, a translation, bottom row 0 0 0 1)");
  Eigen::Isometry3d out;
  out.matrix() = t;
  return out;
}

py::array_t<std::uint8_t> rgbArray(const io::RgbImage& image) {
  py::array_t<std::uint8_t> out({image.height, image.width, 3});
  std::copy(image.rgb.begin(), image.rgb.end(), out.mutable_data());
  return out;
}

// --- detections ---------------------------------------------------------------

// One frame's detections, copied out of the pipeline (the next frame does not
// change them); numpy arrays made when asked for.
struct Detections {
  VisionFrame frame;
  int width = 0, height = 0;
  double increment = 0.0;
  std::shared_ptr<const Config> config;

  int rays() const { return frame.numRays(); }
  int types() const { return frame.numTypes(); }

  template <typename F>
  py::array_t<double> perRay(F f) const {
    py::array_t<double> out(rays());
    double* p = out.mutable_data();
    for (int k = 0; k < rays(); ++k) p[k] = f(frame.ray(k));
    return out;
  }
  // (rays, types): f(detection), NaN where the type was not found.
  template <typename F>
  py::array_t<double> perDetection(F f) const {
    py::array_t<double> out({rays(), types()});
    double* p = out.mutable_data();
    for (int k = 0; k < rays(); ++k)
      for (int t = 0; t < types(); ++t) {
        const Detection& d = frame.at(k, t);
        *p++ = d.valid ? f(d) : std::numeric_limits<double>::quiet_NaN();
      }
    return out;
  }
  py::dict toDict() const {
    const std::string text =
        io::visionJson(width, height, frame, config->objects, increment, true);
    return py::module_::import("json").attr("loads")(text).cast<py::dict>();
  }
};

// --- the pipeline and the loop ------------------------------------------------

struct Pipeline {
  std::shared_ptr<const Config> config;
  std::unique_ptr<VisionPipeline> pipeline;
  std::mutex mutex;  // process() runs without the GIL

  Pipeline(const RobotConfig& c, const ColorTable& table)
      : config(std::make_shared<const Config>(c.config)),
        pipeline(std::make_unique<VisionPipeline>(
            orRaise(VisionPipeline::create(c.config, table)))) {}

  Detections process(const py::object& image, const py::object& pose, const std::string& format) {
    const Frame frame = frameOf(image, format);
    const ImageView& view = frame.view;
    const std::optional<Eigen::Isometry3d> p = poseOf(pose);
    Detections d;
    Status s = okStatus();
    {
      // Without the GIL (other threads run on), one frame at a time.
      py::gil_scoped_release release;
      std::lock_guard<std::mutex> lock(mutex);
      s = p ? pipeline->process(view, *p, d.frame) : pipeline->process(view, d.frame);
    }
    orRaise(s);
    d.width = view.width;
    d.height = view.height;
    d.increment = config->scan.angleIncrementRad();
    d.config = config;
    return d;
  }

  // The same frame through process() `n` times in C++ (no Python between): the
  // cost the binding adds is process()'s time from Python less this one's.
  double nativeSecondsPerFrame(const py::object& image, int n) {
    const Frame f = frameOf(image, "auto");
    const ImageView& view = f.view;
    std::lock_guard<std::mutex> lock(mutex);
    VisionFrame frame;
    orRaise(pipeline->process(view, frame));
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) (void)pipeline->process(view, frame);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / n;
  }
};

struct Sonar {
  std::shared_ptr<const Config> config;
  std::unique_ptr<VisualSonar> sonar;
  std::vector<double> scan;
  std::mutex mutex;          // add_frame runs without the GIL: one call at a time
  bool frame_done = false;   // the next input starts a new frame's warnings
  double frame_t = 0.0;      // the last frame's stamp

  Sonar(const RobotConfig& c, const ColorTable& table)
      : config(std::make_shared<const Config>(c.config)),
        sonar(std::make_unique<VisualSonar>(orRaise(VisualSonar::create(c.config, table)))) {}

  // The warnings are those of one frame: the odometry before it and the frame.
  void newInput() {
    if (frame_done) sonar->clearWarnings();
    frame_done = false;
  }

  void addOdometry(double t, double x, double y, double theta, long id) {
    std::lock_guard<std::mutex> lock(mutex);
    newInput();
    sonar->addOdometry(t, x, y, theta, id);
  }

  bool addFrame(double t, const py::object& image, const py::object& pose,
                const std::string& format) {
    std::optional<Frame> frame;
    if (!image.is_none()) frame = frameOf(image, format);
    const std::optional<Eigen::Isometry3d> p = poseOf(pose);
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(mutex);
    newInput();
    frame_done = true;
    frame_t = t;
    if (!frame) return sonar->addFrameWithoutVision(t);
    return sonar->addFrame(t, frame->view, p.value_or(sonar->pipeline().configuredPose()));
  }

  py::array_t<double> scanArray() {
    std::lock_guard<std::mutex> lock(mutex);
    sonar->scan(sonar->avoidMask(), scan);
    py::array_t<double> out(static_cast<py::ssize_t>(scan.size()));
    std::copy(scan.begin(), scan.end(), out.mutable_data());
    return out;
  }

  py::dict command(std::optional<double> now) {
    std::lock_guard<std::mutex> lock(mutex);
    const WanderCommand c = sonar->command(now ? *now : sonar->time());
    py::dict d;
    d["forward_mps"] = c.forward_mps;
    d["turn_rad_s"] = c.turn_rad_s;
    d["speed_fraction"] = c.speed_fraction;
    d["backing_up"] = c.backing_up;
    return d;
  }

  // The model's points: one row (slice angle, type, x, y, last seen, moved
  // since) per (slice, type) that holds one.
  py::dict modelPoints() {
    std::lock_guard<std::mutex> lock(mutex);
    const RadialModel& m = sonar->model();
    std::vector<double> rows;
    for (int k = 0; k < m.numAngles(); ++k)
      for (int t = 0; t < m.numTypes(); ++t) {
        const ModelPoint p = m.at(k, t);
        if (!p.valid) continue;
        rows.insert(rows.end(),
                    {k * m.angleIncrementRad(), double(t), p.x_m, p.y_m, p.last_seen_s, p.moved_m});
      }
    constexpr std::size_t kCols = 6;
    const py::ssize_t n = static_cast<py::ssize_t>(rows.size() / kCols);
    py::array_t<double> angle(n), x(n), y(n), seen(n), moved(n);
    py::array_t<int> type(n);
    for (py::ssize_t i = 0; i < n; ++i) {
      const double* row = &rows[kCols * static_cast<std::size_t>(i)];
      angle.mutable_data()[i] = row[0];
      type.mutable_data()[i] = static_cast<int>(row[1]);
      x.mutable_data()[i] = row[2];
      y.mutable_data()[i] = row[3];
      seen.mutable_data()[i] = row[4];
      moved.mutable_data()[i] = row[5];
    }
    py::dict d;
    d["angle_rad"] = angle;
    d["type"] = type;
    d["x_m"] = x;
    d["y_m"] = y;
    d["last_seen_s"] = seen;
    d["moved_m"] = moved;
    return d;
  }

  // vsonar run's JSON line of the last frame, as a dict: its warnings as run
  // says them (a frame's by `name`, an odometry sample's by `odometry` and the
  // id given to add_odometry, run's line in the CSV).
  py::dict record(int frame, const std::string& name, const std::string& odometry) {
    std::lock_guard<std::mutex> lock(mutex);
    io::RunRecord r = io::frameRecord(*sonar, frame, frame_t, name, scan);
    for (const SonarWarning& w : sonar->warnings())
      r.warnings.push_back(io::sonarWarningText(w, name, odometry));
    const std::string line = io::runJsonLine(r, config->objects);
    return py::module_::import("json").attr("loads")(line).cast<py::dict>();
  }

  std::vector<std::string> warnings() {
    std::lock_guard<std::mutex> lock(mutex);
    std::vector<std::string> out;
    for (const SonarWarning& w : sonar->warnings()) out.push_back(w.text);
    return out;
  }

  Detections detections() {
    std::lock_guard<std::mutex> lock(mutex);
    Detections d;
    d.frame = sonar->vision();
    d.width = config->camera.camera_info.image_width;
    d.height = config->camera.camera_info.image_height;
    d.increment = config->scan.angleIncrementRad();
    d.config = config;
    return d;
  }
};

// --- training -----------------------------------------------------------------

// Labels of one training image: (H, W) uint8 class ids (255: no example), or
// (H, W, 3) RGB painted in the classes' display_rgb (vsonar train --labels).
LabelImage labelsOf(const py::object& labels, int width, int height, const Config& c) {
  LabelImage out;
  out.width = width;
  out.height = height;
  if (labels.is_none()) {
    out.ids.assign(static_cast<std::size_t>(width) * height, kNoLabel);
    return out;
  }
  const py::array given = py::array::ensure(labels);
  if (!given || given.dtype().kind() != 'u' || given.itemsize() != 1)
    raise("labels: an array of uint8 is needed (class ids, or RGB painted in display_rgb)");
  // Contiguous (a copy only when the mask is a strided view).
  const auto a = py::array_t<std::uint8_t, py::array::c_style>::ensure(given);
  if (!a) raise("labels: an array of uint8 is needed");
  if (a.shape(0) != height || a.shape(1) != width)
    raise("labels: " + std::to_string(a.shape(1)) + "x" + std::to_string(a.shape(0)) +
          " but the image is " + std::to_string(width) + "x" + std::to_string(height));
  if (a.ndim() == 2) {
    out.ids.assign(a.data(), a.data() + static_cast<std::size_t>(width) * height);
    const int n = static_cast<int>(c.colors.classes.size());
    for (std::uint8_t id : out.ids)
      if (id != kNoLabel && id >= n)
        raise("labels: class id " + std::to_string(id) + " is not defined (the config has " +
              std::to_string(n) + " classes; 255: no example)");
    return out;
  }
  if (a.ndim() == 3 && a.shape(2) == 3) return labelsFromMask(a.data(), width, height, c.colors.classes);
  raise("labels: shape (H, W) of class ids or (H, W, 3) painted in display_rgb");
}

ColorTable train(const RobotConfig& c, const py::sequence& images, const py::object& labels,
                 const py::object& regions) {
  const Config& config = c.config;
  if (config.colors.classes.empty()) raise("no colour classes: define colors.classes in the config");
  const std::size_t n = py::len(images);
  if (n == 0) raise("train: no images");
  const py::sequence label_list =
      labels.is_none() ? py::sequence(py::list()) : labels.cast<py::sequence>();
  if (!labels.is_none() && py::len(label_list) != n)
    raise("train: " + std::to_string(py::len(label_list)) + " label masks for " +
          std::to_string(n) + " images");
  const py::sequence region_list =
      regions.is_none() ? py::sequence(py::list()) : regions.cast<py::sequence>();
  for (const py::handle r : region_list) {
    const py::tuple t = r.cast<py::tuple>();
    if (t.size() != 3) raise("regions: (image index or None, class, [(x, y), ...]) each");
    if (!t[0].is_none() && t[0].cast<std::size_t>() >= n)
      raise("regions: image " + std::to_string(t[0].cast<std::size_t>()) + " of " +
            std::to_string(n) + " images (indices from 0)");
  }
  ColorExamples examples(static_cast<int>(config.colors.classes.size()));
  for (std::size_t i = 0; i < n; ++i) {
    const Frame frame = frameOf(images[i], "auto");  // alive while its view is read
    const ImageView& view = frame.view;
    LabelImage l = labelsOf(labels.is_none() ? py::none() : py::object(label_list[i]), view.width,
                            view.height, config);
    // Regions: (image index or None for every image, class name, [(x, y), ...]).
    {
      for (const py::handle r : region_list) {
        const py::tuple t = r.cast<py::tuple>();
        if (!t[0].is_none() && t[0].cast<std::size_t>() != i) continue;
        const std::string name = t[1].cast<std::string>();
        const int id = classId(config.colors, name);
        if (id < 0) raise("regions: class '" + name + "' is not defined");
        std::vector<Point2> polygon;
        for (const py::handle p : t[2].cast<py::sequence>()) {
          const auto xy = p.cast<std::array<double, 2>>();
          polygon.push_back({xy[0], xy[1]});
        }
        if (polygon.size() < 3) raise("regions: a polygon needs at least 3 points");
        if (fillPolygon(l, polygon, static_cast<std::uint8_t>(id)) == 0)
          raise("regions: the " + name + " polygon covers no pixel of image " + std::to_string(i) +
                " (" + std::to_string(view.width) + "x" + std::to_string(view.height) +
                "; points are pixels x,y from the top left)");
      }
    }
    orRaise(examples.addLabelled(view, l.ids.data(), l.width));
  }
  return orRaise(trainColorTable(examples, config.colors));
}

}  // namespace
}  // namespace vsonar::python

PYBIND11_MODULE(vsonar, m) {
  using namespace vsonar;
  using namespace vsonar::python;
  m.doc() =
      "Visual sonar (Lenser & Veloso): one colour camera as a sonar-like range sensor with "
      "memory. load_config, ColorTable / train, Pipeline.process (one frame's detections), "
      "Sonar (frames + odometry -> the REP-117 scan and the wander command).";
  m.attr("__version__") = VSONAR_VERSION;
  g_error = PyErr_NewExceptionWithDoc("vsonar.Error",
                                      "What the vsonar command reports as an error (exit status 1)",
                                      PyExc_RuntimeError, nullptr);
  m.attr("Error") = py::handle(g_error);
  m.attr("PRESET") = presetPath();

  py::class_<RobotConfig>(m, "Config", "The effective config: a file, overrides, defaults")
      .def_readonly("path", &RobotConfig::path, "The file it was read from")
      .def_property_readonly("yaml", [](const RobotConfig& c) { return io::toYaml(c.config); },
                             "The effective config as YAML (vsonar print-config)")
      .def_property_readonly("width", [](const RobotConfig& c) { return c.config.camera.camera_info.image_width; })
      .def_property_readonly("height", [](const RobotConfig& c) { return c.config.camera.camera_info.image_height; })
      .def_property_readonly("classes", [](const RobotConfig& c) { return classNames(c.config); },
                             "Colour class names; a class id is an index")
      .def_property_readonly("types", [](const RobotConfig& c) { return typeNames(c.config); },
                             "Object type names: the columns of Detections.ranges")
      .def_property_readonly("avoid_types", [](const RobotConfig& c) { return c.config.behavior.avoid_types; })
      .def_property_readonly("table_path", [](const RobotConfig& c) { return c.config.colors.table; })
      .def("__repr__", [](const RobotConfig& c) {
        return "<vsonar.Config " + (c.path.empty() ? std::string("(defaults)") : c.path) + ">";
      });
  m.def("load_config", &loadConfig, py::arg("path") = py::none(),
        py::arg("set") = std::vector<std::string>{},
        "Read a robot config (default: the RoboCup preset, vsonar.PRESET) and apply overrides "
        "'key.path=VALUE' (VALUE in YAML) as vsonar --set does. A bad override raises ValueError, "
        "a bad file vsonar.Error.");

  py::class_<ColorTable>(m, "ColorTable", "A colour table: class id per YUV box (Tekkotsu .tm)")
      .def_static("read", [](const std::string& path) { return orRaise(io::readTmFile(path)).table; },
                  py::arg("path"))
      .def_static("of_config", [](const RobotConfig& c) { return orRaise(io::loadColorTable(c.config)); },
                  py::arg("config"), "The table the config names (colors.table), checked against its classes")
      .def("write", [](const ColorTable& t, const std::string& path) {
             io::TmFile f;
             f.table = t;
             orRaise(io::writeTmFile(path, f));
           }, py::arg("path"), "Write a .tm (whole or not at all)")
      .def("classify", [](const ColorTable& t, const py::object& image, const std::string& format) {
             const Frame f = frameOf(image, format);
             py::array_t<std::uint8_t> out({f.view.height, f.view.width});
             orRaise(classifyImage(t, f.view, out.mutable_data(), f.view.width));
             return out;
           }, py::arg("image"), py::arg("format") = "auto",
           "Class id of every pixel, (H, W) uint8");
  m.def("train", &train, py::arg("config"), py::arg("images"), py::arg("labels") = py::none(),
        py::arg("regions") = py::none(),
        "Train a colour table as vsonar train does: images (H, W, 3) RGB or (H, W, 2) YUYV; "
        "labels per image, (H, W) class ids (255: none) or (H, W, 3) painted in display_rgb; "
        "regions [(image index or None, class name, [(x, y), ...]), ...] added on top.");
  m.def("read_image", [](const std::string& path) { return rgbArray(orRaise(io::readRgbImage(path))); },
        py::arg("path"), "A PNG or JPEG as an (H, W, 3) uint8 RGB array");

  py::class_<Detections>(m, "Detections", "One frame's detections per ground ray and object type")
      .def_property_readonly("types", [](const Detections& d) { return typeNames(*d.config); })
      .def_property_readonly("angles", [](const Detections& d) {
        return d.perRay([](const RayResult& r) { return r.angle_rad; }); }, "(rays,) rad")
      .def_property_readonly("in_view", [](const Detections& d) {
        py::array_t<bool> out(d.rays());
        for (int k = 0; k < d.rays(); ++k) out.mutable_data()[k] = d.frame.ray(k).in_view;
        return out; }, "(rays,) bool")
      .def_property_readonly("visible_start", [](const Detections& d) {
        return d.perRay([](const RayResult& r) { return r.visible_start_m; }); }, "(rays,) m, NaN out of view")
      .def_property_readonly("visible_end", [](const Detections& d) {
        return d.perRay([](const RayResult& r) { return r.visible_end_m; }); }, "(rays,) m, NaN out of view")
      .def_property_readonly("ranges", [](const Detections& d) {
        return d.perDetection([](const Detection& x) {
          return x.at_near_edge ? -std::numeric_limits<double>::infinity() : x.range_m; }); },
        "(rays, types) m: NaN not found, -inf blocked before the near edge of the view")
      .def_property_readonly("x", [](const Detections& d) {
        return d.perDetection([](const Detection& x) { return x.x_m; }); }, "(rays, types) m, robot frame")
      .def_property_readonly("y", [](const Detections& d) {
        return d.perDetection([](const Detection& x) { return x.y_m; }); }, "(rays, types) m, robot frame")
      .def_property_readonly("u", [](const Detections& d) {
        return d.perDetection([](const Detection& x) { return double(x.u); }); }, "(rays, types) image column")
      .def_property_readonly("v", [](const Detections& d) {
        return d.perDetection([](const Detection& x) { return double(x.v); }); }, "(rays, types) image row")
      .def("to_dict", &Detections::toDict, "The JSON of vsonar detect, as a dict")
      .def("__len__", &Detections::rays);

  py::class_<Pipeline>(m, "Pipeline", "The per-frame vision pipeline (the paper's Figure 2)")
      .def(py::init<const RobotConfig&, const ColorTable&>(), py::arg("config"), py::arg("table"))
      .def("process", &Pipeline::process, py::arg("frame"), py::arg("pose") = py::none(),
           py::arg("format") = "auto",
           "One frame, read in place: (H, W, 2) / (H, 2W) uint8 YUYV (format='uyvy' for UYVY) "
           "or (H, W, 3) RGB. pose: robot_T_camera as None (the config's), a 4x4 matrix, "
           "{'xyz', 'rpy'} or (xyz, rpy).")
      .def("_native_seconds_per_frame", &Pipeline::nativeSecondsPerFrame, py::arg("frame"),
           py::arg("n"), "process() n times in C++: the binding's cost is the difference");

  py::class_<Sonar>(m, "Sonar",
                    "The one sonar loop of vsonar run, the ROS node and the simulator: frames "
                    "and odometry in, the radial model, the REP-117 scan and the command out")
      .def(py::init<const RobotConfig&, const ColorTable&>(), py::arg("config"), py::arg("table"))
      .def("add_odometry", &Sonar::addOdometry, py::arg("t"), py::arg("x"), py::arg("y"),
           py::arg("theta"), py::arg("id") = -1,
           "The robot's pose in the odometry frame at t (s, m, m, rad); id comes back in the "
           "warnings about it (vsonar run: the sample's line in odometry.csv)")
      .def("add_frame", &Sonar::addFrame, py::arg("t"), py::arg("frame"),
           py::arg("pose") = py::none(), py::arg("format") = "auto",
           "A frame taken at t (None: a frame without a usable image); False when skipped")
      .def("scan", &Sonar::scanArray,
           "REP-117 ranges of the avoid types, one per slice from angle 0")
      .def_property_readonly("angle_increment",
                             [](const Sonar& s) { return s.sonar->model().angleIncrementRad(); })
      .def("command", &Sonar::command, py::arg("now") = py::none(),
           "The wander command at now (default: the last frame's stamp)")
      .def("model_points", &Sonar::modelPoints,
           "The radial model (Figure 6): arrays angle_rad, type, x_m, y_m, last_seen_s, moved_m "
           "(how far odometry moved the point since it was seen: model.keep_near_m)")
      .def("record", &Sonar::record, py::arg("frame") = 0, py::arg("name") = "",
           py::arg("odometry") = "odometry.csv",
           "vsonar run's JSON line of the last frame, as a dict (frame: its index, name: its "
           "name in the warnings, odometry: the odometry's name in them)")
      .def("warnings", &Sonar::warnings,
           "The loop's warnings about the last frame and the odometry given before it")
      .def_property_readonly("time",
                             [](Sonar& s) {
                               std::lock_guard<std::mutex> lock(s.mutex);
                               return s.sonar->time();
                             })
      .def_property_readonly("last_frame_had_vision",
                             [](Sonar& s) {
                               std::lock_guard<std::mutex> lock(s.mutex);
                               return s.sonar->lastFrameHadVision();
                             })
      .def_property_readonly("detections", &Sonar::detections,
                             "The detections of the last frame with vision");
}
