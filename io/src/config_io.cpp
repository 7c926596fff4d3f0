#include "vsonar/io/config_io.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include "vsonar/angles.hpp"
#include "vsonar/io/tm_file.hpp"
#include "yaml_util.hpp"

namespace vsonar::io {
namespace {

namespace fs = std::filesystem;

using ConfigError = internal::YamlError;
using internal::describe;
using internal::fail;
using internal::checkKeys;
using internal::scalarAs;

// A string field that holds a file path, resolved against the file's folder.
struct PathField {
  std::string& value;
};

// camera.camera_info: the path of a ROS camera_info YAML file, or its keys inline.
struct CameraInfoField {
  CameraInfo& value;
};

// ---------------------------------------------------------------------------
// The field lists: each option struct's keys, once. Decoder and Encoder walk
// them, so unknown-key checks, print-config and parsing cannot drift apart.

template <class V>
void fields(V& v, TrainingOptions& o) {
  v.field("decay_rate", o.decay_rate);
  v.field("min_evidence", o.min_evidence);
  v.field("max_distance_bins", o.max_distance_bins);
}

template <class V>
void fields(V& v, CameraPoseOptions& o) {
  v.field("xyz", o.xyz);
  v.angles("rpy", o.rpy);
}

template <class V>
void fields(V& v, RosMatrix& o) {
  v.field("rows", o.rows);
  v.field("cols", o.cols);
  v.field("data", o.data);
}

template <class V>
void fields(V& v, CameraInfo& o) {
  v.field("image_width", o.image_width);
  v.field("image_height", o.image_height);
  v.field("camera_name", o.camera_name);
  v.field("camera_matrix", o.camera_matrix);
  v.field("distortion_model", o.distortion_model);
  v.field("distortion_coefficients", o.distortion_coefficients);
  v.field("rectification_matrix", o.rectification_matrix);
  v.field("projection_matrix", o.projection_matrix);
}

template <class V>
void fields(V& v, CameraOptions& o) {
  v.field("camera_info", CameraInfoField{o.camera_info});
  v.field("pose", o.pose);
}

template <class V>
void fields(V& v, ScanOptions& o) {
  v.field("angle_increment_deg", o.angle_increment_deg);
  v.field("min_range_m", o.min_range_m);
  v.field("max_range_m", o.max_range_m);
  v.field("smooth_px", o.smooth_px);
  v.field("body_mask", o.body_mask);
}

template <class V>
void fields(V& v, ColorClass& o) {
  v.field("name", o.name);
  v.field("display_rgb", o.display_rgb);
  v.field("confidence", o.confidence);
  v.field("shade_min", o.shades.shade_min);
  v.field("shade_max", o.shades.shade_max);
}

template <class V>
void fields(V& v, ColorOptions& o) {
  v.field("table", PathField{o.table});
  v.field("col", PathField{o.col});
  v.field("unknown_class", o.unknown_class);
  v.field("classes", o.classes);
  v.field("training", o.training);
}

template <class V>
void fields(V& v, ObjectRule& o) {
  v.field("name", o.name);
  v.field("ok", o.ok);
  v.field("best", o.best);
  v.field("k", o.k);
  v.field("min_width_m", o.min_width_m);
  v.field("min_width_rel", o.min_width_rel);
  v.field("min_across_m", o.min_across_m);
  v.field("max_floor_after", o.max_floor_after);
  v.field("floor_after_px", o.floor_after_px);
  v.field("min_best_to_floor_after", o.min_best_to_floor_after);
  v.field("bridge_px", o.bridge_px);
  v.field("bridge_over", o.bridge_over);
  v.field("edge_of", o.edge_of);
  v.field("edge_px", o.edge_px);
  v.field("unless", o.unless);
  v.field("occludes", o.occludes);
  v.field("peek_types", o.peek_types);
  v.field("peek_px", o.peek_px);
  v.field("peek_m", o.peek_m);
  v.field("display_rgb", o.display_rgb);
}

template <class V>
void fields(V& v, ObjectOptions& o) {
  v.field("floor_classes", o.floor_classes);
  v.field("ignore_classes", o.ignore_classes);
  v.field("types", o.types);
  v.field("near_ground_classes", o.near_ground_classes);
  v.field("near_ground_m", o.near_ground_m);
  v.field("near_ground_floor_px", o.near_ground_floor_px);
  v.field("near_ground_share", o.near_ground_share);
  v.field("near_ground_gap_m", o.near_ground_gap_m);
  v.field("near_ground_memory_m", o.near_ground_memory_m);
  v.field("near_ground_learn", o.near_ground_learn);
  v.field("darker_type", o.darker_type);
  v.field("darker_ratio", o.darker_ratio);
  v.field("darker_min_px", o.darker_min_px);
  v.field("darker_ref_px", o.darker_ref_px);
  v.field("darker_min_width_rel", o.darker_min_width_rel);
  v.field("darker_max_range_m", o.darker_max_range_m);
}

template <class V>
void fields(V& v, ModelOptions& o) {
  v.field("too_old_s", o.too_old_s);
  v.field("keep_near_m", o.keep_near_m);
  v.field("keep_near_moved_m", o.keep_near_moved_m);
  v.field("max_gap_m", o.max_gap_m);
  v.field("max_odometry_step_m", o.max_odometry_step_m);
  v.field("max_odometry_step_rad", o.max_odometry_step_rad);
}

template <class V>
void fields(V& v, BehaviorOptions& o) {
  v.field("max_avoid_dist_m", o.max_avoid_dist_m);
  v.field("stop_avoid_dist_m", o.stop_avoid_dist_m);
  v.field("ahead_sigma_deg", o.ahead_sigma_deg);
  v.field("max_speed_mps", o.max_speed_mps);
  v.field("backup_speed_mps", o.backup_speed_mps);
  v.field("max_turn_rad_s", o.max_turn_rad_s);
  v.field("body_length_m", o.body_length_m);
  v.field("body_width_m", o.body_width_m);
  v.field("body_margin_m", o.body_margin_m);
  v.field("corridor_stop_m", o.corridor_stop_m);
  v.field("commit_below", o.commit_below);
  v.field("release_above", o.release_above);
  v.field("min_turn_fraction", o.min_turn_fraction);
  v.field("switch_above", o.switch_above);
  v.field("safety_horizon_s", o.safety_horizon_s);
  v.field("max_blind_travel_m", o.max_blind_travel_m);
  v.field("stale_stop_s", o.stale_stop_s);
  v.field("avoid_types", o.avoid_types);
}

template <class V>
void fields(V& v, Config& o) {
  v.field("camera", o.camera);
  v.field("colors", o.colors);
  v.field("objects", o.objects);
  v.field("scan", o.scan);
  v.field("model", o.model);
  v.field("behavior", o.behavior);
}

// ---------------------------------------------------------------------------
// Decoding.

struct Decoder;

void decodeValue(const YAML::Node& n, const std::string& path, const std::string&, double& out) {
  out = scalarAs<double>(n, path, "a number");
}
void decodeValue(const YAML::Node& n, const std::string& path, const std::string&, int& out) {
  out = scalarAs<int>(n, path, "an integer");
}
void decodeValue(const YAML::Node& n, const std::string& path, const std::string&, bool& out) {
  out = scalarAs<bool>(n, path, "true or false");
}
void decodeValue(const YAML::Node& n, const std::string& path, const std::string&,
                 std::array<double, 2>& out) {
  if (!n.IsSequence() || n.size() != 2) fail(path, "expected 2 numbers [u, v], got " + describe(n));
  for (int i = 0; i < 2; ++i) {
    out[i] = scalarAs<double>(n[i], path + "[" + std::to_string(i) + "]", "a number");
  }
}
void decodeValue(const YAML::Node& n, const std::string& path, const std::string&,
                 std::vector<double>& out) {
  if (!n.IsSequence()) fail(path, "expected a sequence of numbers, got " + describe(n));
  out.clear();
  for (std::size_t i = 0; i < n.size(); ++i) {
    out.push_back(scalarAs<double>(n[i], path + "[" + std::to_string(i) + "]", "a number"));
  }
}
void decodeValue(const YAML::Node& n, const std::string& path, const std::string& base,
                 CameraInfoField out);
void decodeValue(const YAML::Node& n, const std::string& path, const std::string&,
                 std::string& out) {
  out = scalarAs<std::string>(n, path, "a string");
}
void decodeValue(const YAML::Node& n, const std::string& path, const std::string& base,
                 PathField out) {
  out.value = scalarAs<std::string>(n, path, "a file path");
  if (!out.value.empty() && !base.empty() && fs::path(out.value).is_relative()) {
    out.value = (fs::path(base) / out.value).lexically_normal().string();
  }
}
void decodeValue(const YAML::Node& n, const std::string& path, const std::string&,
                 std::array<double, 3>& out) {
  if (!n.IsSequence() || n.size() != 3) fail(path, "expected 3 numbers, got " + describe(n));
  for (int i = 0; i < 3; ++i) {
    out[i] = scalarAs<double>(n[i], path + "[" + std::to_string(i) + "]", "a number");
  }
}
void decodeValue(const YAML::Node& n, const std::string& path, const std::string&,
                 std::array<std::uint8_t, 3>& out) {
  if (!n.IsSequence() || n.size() != 3) {
    fail(path, "expected 3 integers 0..255 (r, g, b), got " + describe(n));
  }
  for (int i = 0; i < 3; ++i) {
    const std::string p = path + "[" + std::to_string(i) + "]";
    const int c = scalarAs<int>(n[i], p, "an integer 0..255");
    if (c < 0 || c > 255) fail(p, "expected an integer 0..255, got " + std::to_string(c));
    out[i] = static_cast<std::uint8_t>(c);
  }
}
template <class T>
void decodeValue(const YAML::Node& n, const std::string& path, const std::string& base,
                 std::vector<T>& out);
template <class T>
auto decodeValue(const YAML::Node& n, const std::string& path, const std::string& base, T& out)
    -> decltype(fields(std::declval<Decoder&>(), out), void());

struct Decoder {
  const YAML::Node& node;
  std::string path;  // "" at the root
  std::string base_dir;
  std::set<std::string> known;

  std::string child(const std::string& key) const { return path.empty() ? key : path + "." + key; }

  template <class T>
  void field(const std::string& key, T&& out) {
    known.insert(key);
    if (const YAML::Node n = node[key]; n && !n.IsNull()) decodeValue(n, child(key), base_dir, out);
  }

  // Angles in radians under `key`, or in degrees under `key_deg`.
  void angles(const std::string& key, std::array<double, 3>& out) {
    const std::string deg = key + "_deg";
    if (node[key] && node[deg]) fail(child(key), "give " + key + " or " + deg + ", not both");
    field(key, out);
    known.insert(deg);
    if (const YAML::Node n = node[deg]; n && !n.IsNull()) {
      decodeValue(n, child(deg), base_dir, out);
      for (double& a : out) a *= kDeg;
    }
  }

  void rejectUnknown() const { checkKeys(node, path, known); }
};

template <class T>
auto decodeValue(const YAML::Node& n, const std::string& path, const std::string& base, T& out)
    -> decltype(fields(std::declval<Decoder&>(), out), void()) {
  if (!n.IsMap()) fail(path.empty() ? "config" : path, "expected a mapping, got " + describe(n));
  Decoder d{n, path, base, {}};
  fields(d, out);
  d.rejectUnknown();
}

// P as a camera_info of this K gives it, [K | 0]: what vsonar assumes of a
// camera_info without one (vsonar reads raw images through K and the
// distortion; P and R describe a rectified image it does not use).
RosMatrix projectionOf(const CameraInfo& info) {
  const std::vector<double>& k = info.camera_matrix.data;
  if (k.size() != 9) return info.projection_matrix;
  return {3, 4, {k[0], k[1], k[2], 0.0, k[3], k[4], k[5], 0.0, k[6], k[7], k[8], 0.0}};
}

bool sameMatrix(const RosMatrix& a, const RosMatrix& b) {
  return a.rows == b.rows && a.cols == b.cols && a.data == b.data;
}

void decodeValue(const YAML::Node& n, const std::string& path, const std::string& base,
                 CameraInfoField out) {
  if (!n.IsScalar()) {
    decodeValue(n, path, base, out.value);
    if (n.IsMap() && n["camera_matrix"] && !n["projection_matrix"])
      out.value.projection_matrix = projectionOf(out.value);
    return;
  }
  std::string file = n.Scalar();
  if (!base.empty() && fs::path(file).is_relative()) file = (fs::path(base) / file).string();
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(path, "cannot read camera_info file " + file);
  std::stringstream text;
  text << in.rdbuf();
  YAML::Node root;
  try {
    root = YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    fail(path, file + " is not a camera_info file (not valid YAML: " + e.msg + ")");
  }
  if (!root.IsMap() || !root["camera_matrix"]) {
    fail(path, file + " is not a camera_info file (no camera_matrix)");
  }
  CameraInfo info;
  try {
    decodeValue(root, "", base, info);
  } catch (const ConfigError& e) {
    fail(path, file + " is not a valid camera_info file: " + e.what());
  }
  if (!root["projection_matrix"]) info.projection_matrix = projectionOf(info);
  out.value = info;
}

template <class T>
void decodeValue(const YAML::Node& n, const std::string& path, const std::string& base,
                 std::vector<T>& out) {
  if (!n.IsSequence()) fail(path, "expected a sequence, got " + describe(n));
  out.clear();
  for (std::size_t i = 0; i < n.size(); ++i) {
    T item{};
    decodeValue(n[i], path + "[" + std::to_string(i) + "]", base, item);
    out.push_back(std::move(item));
  }
}

// ---------------------------------------------------------------------------
// Encoding.

struct Encoder;

YAML::Node encodeValue(double v) {
  // YAML's words for what is not a number (yaml-cpp reads only these).
  if (std::isnan(v)) return YAML::Node(".nan");
  if (std::isinf(v)) return YAML::Node(v > 0 ? ".inf" : "-.inf");
  // Shortest text that reads back to the same double.
  std::ostringstream s;
  s.precision(std::numeric_limits<double>::max_digits10);
  s << v;
  double back = 0;
  for (int p = 1; p <= std::numeric_limits<double>::max_digits10; ++p) {
    std::ostringstream t;
    t.precision(p);
    t << v;
    std::istringstream(t.str()) >> back;
    if (back == v) return YAML::Node(t.str());
  }
  return YAML::Node(s.str());
}
YAML::Node encodeValue(int v) { return YAML::Node(v); }
YAML::Node encodeValue(bool v) { return YAML::Node(v); }
YAML::Node encodeValue(std::vector<double>& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (double x : v) n.push_back(encodeValue(x));
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}
YAML::Node encodeValue(const std::array<double, 2>& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (double x : v) n.push_back(encodeValue(x));
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}
YAML::Node encodeValue(const std::string& v) { return YAML::Node(v); }
YAML::Node encodeValue(PathField v) { return YAML::Node(v.value); }
YAML::Node encodeValue(const std::array<double, 3>& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (double x : v) n.push_back(encodeValue(x));
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}
YAML::Node encodeValue(const std::array<std::uint8_t, 3>& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (std::uint8_t x : v) n.push_back(static_cast<int>(x));
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}
YAML::Node encodeValue(std::vector<std::string>& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (const std::string& x : v) n.push_back(x);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}
template <class T>
auto encodeValue(T& v) -> decltype(fields(std::declval<Encoder&>(), v), YAML::Node());
YAML::Node encodeValue(CameraInfoField v) { return encodeValue(v.value); }

// For people (print-config, a recording's config.yaml): camera_info without
// what vsonar does not use and a reader would assume, P = [K | 0] (or the
// built-in default) and R = I; any other P or R is written, as given. (--set
// encodes everything: a key can be set only where it is.)
void dropUnusedCameraKeys(YAML::Node& root, const CameraInfo& info) {
  YAML::Node n = root["camera"]["camera_info"];
  if (!n.IsMap()) return;
  static const CameraInfo kDefaults;  // named: GCC 12 misreads a temporary's vectors
  if (sameMatrix(info.projection_matrix, projectionOf(info)) ||
      sameMatrix(info.projection_matrix, kDefaults.projection_matrix))
    n.remove("projection_matrix");
  if (sameMatrix(info.rectification_matrix, kDefaults.rectification_matrix))
    n.remove("rectification_matrix");
}
template <class T>
YAML::Node encodeValue(std::vector<T>& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (T& x : v) n.push_back(encodeValue(x));
  return n;
}

struct Encoder {
  YAML::Node node{YAML::NodeType::Map};
  template <class T>
  void field(const std::string& key, T&& v) {
    node[key] = encodeValue(v);
  }
  void angles(const std::string& key, std::array<double, 3>& v) { field(key, v); }
};

template <class T>
auto encodeValue(T& v) -> decltype(fields(std::declval<Encoder&>(), v), YAML::Node()) {
  Encoder e;
  fields(e, v);
  return e.node;
}

std::string parentDir(const std::string& path) {
  return fs::absolute(fs::path(path)).parent_path().lexically_normal().string();
}

}  // namespace

Result<Config> parseConfig(const std::string& yaml_text, const std::string& base_dir,
                           const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    return Error{source_name + ": not valid YAML: " + e.msg + " (line " +
                 std::to_string(e.mark.line + 1) + ")"};
  }
  Config config;
  if (!root || root.IsNull()) return config;  // an empty file: all defaults
  try {
    decodeValue(root, "", base_dir, config);
  } catch (const ConfigError& e) {
    return Error{e.what()};
  }
  return config;
}

Result<Config> applySet(const Config& config, const std::string& assignment,
                        const std::string& base_dir) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    return Error{"--set '" + assignment + "': expected path.to.key=VALUE"};
  }
  const std::string key = assignment.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    return Error{"--set " + key + ": value is not valid YAML: " + e.msg};
  }

  Config copy = config;
  YAML::Node root = encodeValue(copy);
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);

  // Walk to the parent of the last key. Sequence items go by index.
  std::vector<YAML::Node> chain{root};
  std::string walked;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    const YAML::Node& cur = chain.back();
    walked += (walked.empty() ? "" : ".") + parts[i];
    if (parts[i].empty()) return Error{"--set " + key + ": empty key component"};
    if (cur.IsSequence()) {
      std::size_t idx = 0;
      try {
        if (parts[i].find_first_not_of("0123456789") != std::string::npos)
          throw std::invalid_argument(parts[i]);  // "1abc" is no index
        idx = std::stoul(parts[i]);
      } catch (const std::exception&) {
        return Error{"--set " + key + ": " + walked + " is a sequence; index it with a number"};
      }
      if (idx >= cur.size()) {
        return Error{"--set " + key + ": " + walked + " has no item " + parts[i] + " (it has " +
                     std::to_string(cur.size()) + ")"};
      }
      chain.push_back(cur[idx]);
    } else if (cur.IsMap()) {
      YAML::Node next = cur[parts[i]];
      if (!next) return Error{"--set " + key + ": unknown key " + walked};
      chain.push_back(next);
    } else {
      return Error{"--set " + key + ": " + walked + " is a value, not a section"};
    }
  }
  YAML::Node parent = chain.back();
  const std::string& last = parts.back();
  if (last.empty()) return Error{"--set " + key + ": empty key component"};
  if (parent.IsSequence()) {
    std::size_t idx = 0;
    try {
      idx = std::stoul(last);
    } catch (const std::exception&) {
      return Error{"--set " + key + ": index the sequence with a number"};
    }
    if (idx >= parent.size()) return Error{"--set " + key + ": no item " + last};
    parent[idx] = value;
  } else if (parent.IsMap()) {
    // An angle in degrees replaces the radians key and vice versa.
    constexpr const char* kDeg = "_deg";
    if (last.size() > 4 && last.compare(last.size() - 4, 4, kDeg) == 0) {
      parent.remove(last.substr(0, last.size() - 4));
    } else {
      parent.remove(last + kDeg);
    }
    parent[last] = value;
  } else {
    return Error{"--set " + key + ": parent is a value, not a section"};
  }

  Config out;
  try {
    decodeValue(root, "", base_dir, out);
  } catch (const ConfigError& e) {
    return Error{"--set " + key + ": " + e.what()};
  }
  return out;
}

std::string toYaml(const Config& config) {
  Config copy = config;
  YAML::Node root = encodeValue(copy);
  dropUnusedCameraKeys(root, config.camera.camera_info);
  YAML::Emitter out;
  out << root;
  // Angles are stored in radians (`rpy`); a config usually gives them in
  // degrees (`rpy_deg`), so each rpy line also says them in degrees, as a
  // comment that the loader skips (issue 16).
  std::istringstream lines(std::string(out.c_str()) + "\n");
  std::string text;
  for (std::string line; std::getline(lines, line);) {
    const std::size_t key = line.find("rpy: [");
    if (key != std::string::npos && line.find_first_not_of(' ') == key && line.back() == ']') {
      std::istringstream values(line.substr(key + 6, line.size() - key - 7));
      std::string degrees;
      for (std::string v; std::getline(values, v, ',');) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.6g", std::strtod(v.c_str(), nullptr) / kDeg);
        degrees += (degrees.empty() ? "" : ", ") + std::string(buf);
      }
      line += "  # rpy_deg: [" + degrees + "]";
    }
    text += line + "\n";
  }
  return text;
}

Result<LoadedConfig> loadConfig(const std::string& path, const std::vector<std::string>& sets,
                                ConfigErrorKind* kind) {
  auto failWith = [kind](ConfigErrorKind k, std::string message) -> Result<LoadedConfig> {
    if (kind != nullptr) *kind = k;
    return Error{std::move(message)};
  };
  if (kind != nullptr) *kind = ConfigErrorKind::kNone;
  LoadedConfig loaded;
  loaded.path = path;
  if (!path.empty()) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return failWith(ConfigErrorKind::kFile, path + ": cannot read config file");
    std::stringstream text;
    text << in.rdbuf();
    Result<Config> parsed = parseConfig(text.str(), parentDir(path), path);
    if (!parsed) {
      const std::string& e = parsed.error();
      return failWith(ConfigErrorKind::kFile, e.rfind(path, 0) == 0 ? e : path + ": " + e);
    }
    loaded.config = std::move(parsed).value();
  }
  const std::string cwd = fs::current_path().string();
  for (const std::string& s : sets) {
    Result<Config> next = applySet(loaded.config, s, cwd);
    if (!next) return failWith(ConfigErrorKind::kUsage, next.error());
    loaded.config = std::move(next).value();
  }
  ColorOptions& colors = loaded.config.colors;
  if (!colors.col.empty()) {
    if (!colors.classes.empty()) {
      return failWith(ConfigErrorKind::kFile,
                      "colors: give either colors.col or colors.classes, not both");
    }
    Result<std::vector<ColorClass>> classes = readColFile(colors.col);
    if (!classes) return failWith(ConfigErrorKind::kFile, classes.error());
    colors.classes = std::move(classes).value();
    colors.col.clear();  // the classes now stand in the config itself
  }
  if (Status s = validate(loaded.config); !s) {
    return failWith(sets.empty() ? ConfigErrorKind::kFile : ConfigErrorKind::kUsage,
                    (path.empty() ? std::string() : path + ": ") + s.error());
  }
  return loaded;
}

}  // namespace vsonar::io
