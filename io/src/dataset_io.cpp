#include "vsonar/io/dataset_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "cv_image.hpp"
#include "json_util.hpp"

namespace vsonar::io {
namespace {

using internal::Json;
using internal::number;
using internal::round4;
using internal::round6;

Json matrixJson(const RosMatrix& m) {
  Json j;
  j["rows"] = m.rows;
  j["cols"] = m.cols;
  j["data"] = m.data;
  return j;
}

Json cameraInfoJson(const CameraInfo& c) {
  Json j;
  j["image_width"] = c.image_width;
  j["image_height"] = c.image_height;
  j["camera_name"] = c.camera_name;
  j["camera_matrix"] = matrixJson(c.camera_matrix);
  j["distortion_model"] = c.distortion_model;
  j["distortion_coefficients"] = matrixJson(c.distortion_coefficients);
  j["rectification_matrix"] = matrixJson(c.rectification_matrix);
  j["projection_matrix"] = matrixJson(c.projection_matrix);
  return j;
}

// Reading: every failure names the key path.
struct ParseError {
  std::string path, what;
};

const Json& need(const Json& j, const std::string& key, const std::string& path) {
  if (!j.is_object()) throw ParseError{path, "expected an object"};
  const auto it = j.find(key);
  if (it == j.end()) throw ParseError{path.empty() ? key : path + "." + key, "missing"};
  return *it;
}

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

double toNumber(const Json& j, const std::string& path) {
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) {
    const std::string s = j.get<std::string>();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
  }
  if (j.is_null()) return std::numeric_limits<double>::quiet_NaN();
  throw ParseError{path, "expected a number"};
}

double finite(const Json& j, const std::string& path) {
  const double v = toNumber(j, path);
  if (!std::isfinite(v)) throw ParseError{path, "expected a finite number"};
  return v;
}

std::string text(const Json& j, const std::string& path) {
  if (!j.is_string()) throw ParseError{path, "expected a string"};
  return j.get<std::string>();
}

bool flag(const Json& j, const std::string& path) {
  if (!j.is_boolean()) throw ParseError{path, "expected true or false"};
  return j.get<bool>();
}

int integer(const Json& j, const std::string& path) {
  if (!j.is_number_integer()) throw ParseError{path, "expected an integer"};
  return j.get<int>();
}

RosMatrix parseMatrix(const Json& j, const std::string& path) {
  RosMatrix m;
  m.rows = integer(need(j, "rows", path), join(path, "rows"));
  m.cols = integer(need(j, "cols", path), join(path, "cols"));
  const Json& data = need(j, "data", path);
  if (!data.is_array()) throw ParseError{join(path, "data"), "expected a list of numbers"};
  for (std::size_t i = 0; i < data.size(); ++i)
    m.data.push_back(finite(data[i], join(path, "data") + "[" + std::to_string(i) + "]"));
  if (m.rows < 0 || m.cols < 0 ||
      static_cast<std::size_t>(m.rows) * static_cast<std::size_t>(m.cols) != m.data.size())
    throw ParseError{path, "rows x cols does not match the data"};
  return m;
}

CameraInfo parseCameraInfo(const Json& j, const std::string& path) {
  CameraInfo c;
  c.image_width = integer(need(j, "image_width", path), join(path, "image_width"));
  c.image_height = integer(need(j, "image_height", path), join(path, "image_height"));
  if (j.contains("camera_name")) c.camera_name = text(j["camera_name"], join(path, "camera_name"));
  c.camera_matrix = parseMatrix(need(j, "camera_matrix", path), join(path, "camera_matrix"));
  c.distortion_model = text(need(j, "distortion_model", path), join(path, "distortion_model"));
  c.distortion_coefficients =
      parseMatrix(need(j, "distortion_coefficients", path), join(path, "distortion_coefficients"));
  if (j.contains("rectification_matrix"))
    c.rectification_matrix =
        parseMatrix(j["rectification_matrix"], join(path, "rectification_matrix"));
  if (j.contains("projection_matrix"))
    c.projection_matrix = parseMatrix(j["projection_matrix"], join(path, "projection_matrix"));
  return c;
}

std::array<double, 3> triple(const Json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 3) throw ParseError{path, "expected 3 numbers"};
  return {finite(j[0], path + "[0]"), finite(j[1], path + "[1]"), finite(j[2], path + "[2]")};
}

std::string percent(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f%%", 100 * v);
  return b;
}

}  // namespace

bool looksLikeDatasetScene(const std::string& json) {
  const Json j = Json::parse(json, nullptr, false);
  return j.is_object() && j.contains("format") && j["format"] == kDatasetSceneFormat;
}

bool looksLikeEvalResult(const std::string& json) {
  const Json j = Json::parse(json, nullptr, false);
  return j.is_object() && j.contains("format") && j["format"] == kEvalFormat;
}

std::string datasetSceneJson(const DatasetScene& s) {
  Json root;
  root["format"] = kDatasetSceneFormat;
  root["version"] = 1;
  root["name"] = s.name;
  root["image"] = s.image;
  root["labels"] = s.labels;
  root["seed"] = s.seed;
  Json camera;
  camera["camera_info"] = cameraInfoJson(s.camera_info);
  Json pose;
  pose["xyz"] = {round6(s.xyz[0]), round6(s.xyz[1]), round6(s.xyz[2])};
  pose["rpy"] = {round6(s.rpy[0]), round6(s.rpy[1]), round6(s.rpy[2])};
  camera["pose"] = pose;
  root["camera"] = camera;
  Json classes = Json::array();
  for (const ColorClass& c : s.classes) {
    Json k;
    k["name"] = c.name;
    k["display_rgb"] = c.display_rgb;
    classes.push_back(k);
  }
  root["classes"] = classes;
  Json conditions = Json::object();
  for (const auto& [key, values] : s.conditions) {
    if (values.size() == 1)
      conditions[key] = number(round4(values[0]));
    else {
      Json a = Json::array();
      for (double v : values) a.push_back(number(round4(v)));
      conditions[key] = a;
    }
  }
  root["conditions"] = conditions;
  root["angle_increment_rad"] = round6(s.angle_increment_rad);
  Json rays = Json::array();
  for (const RayTruth& r : s.truth.rays) {
    Json ray;
    ray["angle_rad"] = round6(r.angle_rad);
    ray["in_view"] = r.in_view;
    if (r.in_view) {
      ray["visible_start_m"] = number(round4(r.visible_start_m));
      ray["visible_end_m"] = number(round4(r.visible_end_m));
      Json objects = Json::object();
      for (const TruthObject& t : r.objects) {
        Json o;
        o["range_m"] = number(round4(t.range_m));
        o["kind"] = truthKindName(t.kind);
        o["class"] = t.color_class;
        o["seen"] = t.seen;
        o["near_edge"] = t.near_edge;
        objects[t.type] = o;
      }
      ray["objects"] = objects;
    }
    rays.push_back(ray);
  }
  root["rays"] = rays;
  return root.dump(1) + "\n";
}

Result<DatasetScene> parseDatasetScene(const std::string& json, const std::string& origin) {
  const Json root = Json::parse(json, nullptr, false);
  if (root.is_discarded()) return Error{origin + ": not valid JSON"};
  try {
    if (!root.is_object() || !root.contains("format") || root["format"] != kDatasetSceneFormat)
      throw ParseError{"format", std::string("expected \"") + kDatasetSceneFormat + "\""};
    DatasetScene s;
    s.name = text(need(root, "name", ""), "name");
    s.image = text(need(root, "image", ""), "image");
    s.labels = text(need(root, "labels", ""), "labels");
    for (const std::string* f : {&s.image, &s.labels}) {
      if (f->empty() || f->find('/') != std::string::npos || *f == "." || *f == "..")
        throw ParseError{f == &s.image ? "image" : "labels",
                         "expected a file name in the scene's folder, got '" + *f + "'"};
    }
    if (root.contains("seed")) s.seed = static_cast<unsigned>(integer(root["seed"], "seed"));
    const Json& camera = need(root, "camera", "");
    s.camera_info = parseCameraInfo(need(camera, "camera_info", "camera"), "camera.camera_info");
    const Json& pose = need(camera, "pose", "camera");
    s.xyz = triple(need(pose, "xyz", "camera.pose"), "camera.pose.xyz");
    s.rpy = triple(need(pose, "rpy", "camera.pose"), "camera.pose.rpy");
    const Json& classes = need(root, "classes", "");
    if (!classes.is_array()) throw ParseError{"classes", "expected a list"};
    for (std::size_t i = 0; i < classes.size(); ++i) {
      const std::string p = "classes[" + std::to_string(i) + "]";
      ColorClass c;
      c.name = text(need(classes[i], "name", p), p + ".name");
      const Json& rgb = need(classes[i], "display_rgb", p);
      if (!rgb.is_array() || rgb.size() != 3)
        throw ParseError{p + ".display_rgb", "expected 3 numbers"};
      for (int k = 0; k < 3; ++k) {
        const int v = integer(rgb[static_cast<std::size_t>(k)], p + ".display_rgb");
        if (v < 0 || v > 255) throw ParseError{p + ".display_rgb", "expected 0..255"};
        c.display_rgb[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(v);
      }
      s.classes.push_back(c);
    }
    s.angle_increment_rad = finite(need(root, "angle_increment_rad", ""), "angle_increment_rad");
    if (!(s.angle_increment_rad > 0)) throw ParseError{"angle_increment_rad", "must be > 0"};
    if (root.contains("conditions") && root["conditions"].is_object()) {
      for (const auto& [key, value] : root["conditions"].items()) {
        std::vector<double> v;
        if (value.is_array())
          for (const Json& x : value) v.push_back(toNumber(x, "conditions." + key));
        else
          v.push_back(toNumber(value, "conditions." + key));
        s.conditions.emplace_back(key, v);
      }
    }
    const Json& rays = need(root, "rays", "");
    if (!rays.is_array()) throw ParseError{"rays", "expected a list"};
    for (std::size_t i = 0; i < rays.size(); ++i) {
      const std::string p = "rays[" + std::to_string(i) + "]";
      const Json& r = rays[i];
      RayTruth rt;
      rt.angle_rad = finite(need(r, "angle_rad", p), p + ".angle_rad");
      rt.in_view = flag(need(r, "in_view", p), p + ".in_view");
      if (rt.in_view) {
        rt.visible_start_m = finite(need(r, "visible_start_m", p), p + ".visible_start_m");
        rt.visible_end_m = toNumber(need(r, "visible_end_m", p), p + ".visible_end_m");
        const Json& objects = need(r, "objects", p);
        if (!objects.is_object()) throw ParseError{p + ".objects", "expected an object"};
        for (const auto& [type, o] : objects.items()) {
          const std::string q = p + ".objects." + type;
          TruthObject t;
          t.type = type;
          t.range_m = finite(need(o, "range_m", q), q + ".range_m");
          if (!(t.range_m >= 0)) throw ParseError{q + ".range_m", "must be >= 0"};
          const std::string kind = text(need(o, "kind", q), q + ".kind");
          const std::optional<TruthKind> k = parseTruthKind(kind);
          if (!k)
            throw ParseError{q + ".kind", "unknown kind '" + kind +
                                              "' (wall, obstacle, robot, ball, tape, line)"};
          t.kind = *k;
          if (o.contains("class")) t.color_class = text(o["class"], q + ".class");
          if (o.contains("seen")) t.seen = flag(o["seen"], q + ".seen");
          if (o.contains("near_edge")) t.near_edge = flag(o["near_edge"], q + ".near_edge");
          rt.objects.push_back(t);
        }
        std::sort(rt.objects.begin(), rt.objects.end(),
                  [](const TruthObject& a, const TruthObject& b) { return a.range_m < b.range_m; });
      }
      s.truth.rays.push_back(std::move(rt));
    }
    return s;
  } catch (const ParseError& e) {
    return Error{origin + ": " + e.path + ": " + e.what};
  } catch (const Json::exception& e) {
    return Error{origin + ": malformed: " + e.what()};
  }
}

Status checkSameClasses(const std::vector<ColorClass>& dataset, const ColorOptions& config,
                        const std::string& origin) {
  auto list = [](const std::vector<ColorClass>& c) {
    std::string s;
    for (const ColorClass& k : c) s += (s.empty() ? "" : ", ") + k.name;
    return s;
  };
  bool same = dataset.size() == config.classes.size();
  for (std::size_t i = 0; same && i < dataset.size(); ++i)
    same = dataset[i].name == config.classes[i].name &&
           dataset[i].display_rgb == config.classes[i].display_rgb;
  if (same) return okStatus();
  return Error{origin + ": the dataset's classes (" + list(dataset) +
               ") differ from the config's (" + list(config.classes) +
               "): make the dataset with this config"};
}

std::string evalJson(const EvalSummary& sum, const std::vector<SceneScore>& scenes,
                     const std::vector<std::pair<std::string, std::string>>& meta,
                     double match_tolerance, int worst) {
  Json root;
  root["format"] = kEvalFormat;
  for (const auto& [k, v] : meta) root[k] = v;
  root["match_tolerance"] = match_tolerance;
  root["scenes"] = sum.scenes;
  root["rays_in_view"] = sum.rays_in_view;
  root["objects"] = sum.objects;
  root["found"] = sum.found;
  root["recall"] = round4(sum.recall);
  Json by_kind = Json::object(), counts = Json::object();
  for (int i = 0; i < kNumTruthKinds; ++i) {
    const KindScore& k = sum.by_kind[static_cast<std::size_t>(i)];
    if (k.objects == 0) continue;
    const char* name = truthKindName(static_cast<TruthKind>(i));
    by_kind[name] = round4(static_cast<double>(k.found) / k.objects);
    counts[name] = {{"objects", k.objects}, {"found", k.found}};
  }
  root["recall_by_kind"] = by_kind;
  root["objects_by_kind"] = counts;
  root["false_obstacle_rays"] = sum.false_obstacle_rays;
  root["false_obstacle_rate"] = round4(sum.false_obstacle_rate);
  root["lines_as_obstacles"] = sum.lines_as_obstacles;
  root["range_samples"] = sum.range_samples;
  root["range_error_median_px"] = round4(sum.range_error_median_px);
  root["range_error_p95_px"] = round4(sum.range_error_p95_px);
  root["range_error_median_rel"] = round4(sum.range_error_median_rel);
  root["range_error_p95_rel"] = round4(sum.range_error_p95_rel);
  root["confusion"] = sum.confusion;
  root["missed_seen_as"] = sum.missed_seen_as;
  auto sceneJson = [](const SceneScore& s) {
    Json j;
    j["name"] = s.name;
    j["errors"] = s.errors();
    j["objects"] = s.objects;
    j["found"] = s.found;
    j["misses"] = s.misses();
    j["false_obstacle_rays"] = s.false_obstacle_rays;
    j["lines_as_obstacles"] = s.lines_as_obstacles;
    j["rays_in_view"] = s.rays_in_view;
    return j;
  };
  Json w = Json::array();
  for (std::size_t i = 0; i < sum.worst.size() && static_cast<int>(i) < worst; ++i)
    w.push_back(sceneJson(scenes[static_cast<std::size_t>(sum.worst[i])]));
  root["worst_scenes"] = w;
  Json all = Json::array();
  for (const SceneScore& s : scenes) {
    Json j = sceneJson(s);
    // Every miss and false report, for finding out why (docs/dataset.md).
    Json marks = Json::array();
    for (const EvalMark& m : s.marks) {
      static const char* const kWhat[] = {"missed", "false_obstacle", "line_as_obstacle"};
      Json e;
      e["what"] = kWhat[static_cast<int>(m.what)];
      e["angle_rad"] = round4(m.angle_rad);
      e["range_m"] = m.at_near_edge ? Json("-inf") : Json(round4(m.range_m));
      e["label"] = m.label;
      marks.push_back(e);
    }
    j["marks"] = marks;
    all.push_back(j);
  }
  root["scene_scores"] = all;
  return root.dump(2) + "\n";
}

std::string evalTable(const EvalSummary& sum, const std::vector<SceneScore>& scenes, int worst) {
  std::ostringstream o;
  char line[256];
  std::snprintf(line, sizeof line, "%d scenes, %d rays in view, %d objects\n", sum.scenes,
                sum.rays_in_view, sum.objects);
  o << line;
  o << "  kind        objects   found   recall\n";
  for (int i = 0; i < kNumTruthKinds; ++i) {
    const KindScore& k = sum.by_kind[static_cast<std::size_t>(i)];
    if (k.objects == 0) continue;
    std::snprintf(line, sizeof line, "  %-10s %8d %7d   %s\n",
                  truthKindName(static_cast<TruthKind>(i)), k.objects, k.found,
                  percent(static_cast<double>(k.found) / k.objects).c_str());
    o << line;
  }
  std::snprintf(line, sizeof line, "  %-10s %8d %7d   %s\n", "all", sum.objects, sum.found,
                percent(sum.recall).c_str());
  o << line;
  std::snprintf(line, sizeof line,
                "false obstacles on %d of %d rays (%s), %d of them lines taken for obstacles\n",
                sum.false_obstacle_rays, sum.rays_in_view, percent(sum.false_obstacle_rate).c_str(),
                sum.lines_as_obstacles);
  o << line;
  std::snprintf(
      line, sizeof line,
      "range error of found objects (%d): median %.2f px / %.1f%%, p95 %.2f px / %.1f%%\n",
      sum.range_samples, sum.range_error_median_px, 100 * sum.range_error_median_rel,
      sum.range_error_p95_px, 100 * sum.range_error_p95_rel);
  o << line;
  // What the table saw where objects were missed, most first.
  for (int i = 0; i < kNumTruthKinds; ++i) {
    const auto row = sum.missed_seen_as.find(truthKindName(static_cast<TruthKind>(i)));
    if (row == sum.missed_seen_as.end()) continue;
    std::vector<std::pair<int, std::string>> by_count;
    for (const auto& [cls, n] : row->second) by_count.emplace_back(-n, cls);
    std::sort(by_count.begin(), by_count.end());
    o << "missed " << row->first << " seen as:";
    for (std::size_t j = 0; j < by_count.size(); ++j)
      o << (j ? ", " : " ") << by_count[j].second << " " << -by_count[j].first;
    o << "\n";
  }
  if (!sum.worst.empty() && worst > 0) {
    o << "worst scenes:";
    for (std::size_t i = 0; i < sum.worst.size() && static_cast<int>(i) < worst; ++i) {
      const SceneScore& s = scenes[static_cast<std::size_t>(sum.worst[i])];
      std::snprintf(line, sizeof line, " %s (%d missed, %d false)", s.name.c_str(), s.misses(),
                    s.false_obstacle_rays);
      o << line << (i + 1 < sum.worst.size() && static_cast<int>(i) + 1 < worst ? "," : "");
    }
    o << "\n";
  }
  return o.str();
}

std::array<std::uint8_t, 3> truthKindColour(TruthKind kind) {
  switch (kind) {
    case TruthKind::kWall:
      return {255, 255, 255};
    case TruthKind::kObstacle:
      return {255, 0, 255};
    case TruthKind::kRobot:
      return {230, 40, 40};
    case TruthKind::kBall:
      return {255, 140, 0};
    case TruthKind::kTape:
      return {0, 230, 230};
    case TruthKind::kLine:
      return {160, 160, 255};
  }
  return {255, 255, 255};
}

RgbImage drawEvalPanels(const RgbImage& figure1, const RgbImage& segmentation,
                        const RgbImage& truth_image, int scale, const ScanGeometry& geometry,
                        const SceneTruth& truth, const SceneScore& score) {
  const PlacedCamera& camera = geometry.camera();
  auto at = [&](double angle, double range) -> std::optional<cv::Point> {
    if (!camera.placed() || !std::isfinite(range)) return std::nullopt;
    const std::optional<Eigen::Vector2d> uv =
        camera.pointToPixel({range * std::cos(angle), range * std::sin(angle), 0.0});
    if (!uv) return std::nullopt;
    return cv::Point(static_cast<int>((uv->x() + 0.5) * scale),
                     static_cast<int>((uv->y() + 0.5) * scale));
  };
  auto scaled = [&](const RgbImage& image) {
    cv::Mat bgr = internal::bgrFromRgb(image), out;
    cv::resize(bgr, out, cv::Size(image.width * scale, image.height * scale), 0, 0,
               cv::INTER_NEAREST);
    return out;
  };
  cv::Mat left = internal::bgrFromRgb(figure1);
  cv::Mat middle = scaled(segmentation);
  cv::Mat right = scaled(truth_image);
  cv::addWeighted(right, 0.55, cv::Mat(right.size(), right.type(), cv::Scalar(0, 0, 0)), 0.45, 0,
                  right);
  // The truth: every true object where its boundary is, in its kind's colour.
  bool kinds[kNumTruthKinds] = {};
  const int r = std::max(3, scale + 1);
  for (const RayTruth& rt : truth.rays) {
    if (!rt.in_view) continue;
    for (const TruthObject& t : rt.objects) {
      const std::optional<cv::Point> p = at(rt.angle_rad, t.range_m);
      if (!p) continue;
      kinds[static_cast<int>(t.kind)] = true;
      const cv::Scalar c = internal::bgr(truthKindColour(t.kind));
      if (t.seen) {
        cv::circle(right, *p, r + 1, cv::Scalar(0, 0, 0), cv::FILLED, cv::LINE_AA);
        cv::circle(right, *p, r, c, cv::FILLED, cv::LINE_AA);
      } else {
        cv::circle(right, *p, r, c, 1, cv::LINE_AA);  // hidden behind something
      }
    }
  }
  // What went wrong, on the Figure-1 panel.
  for (const EvalMark& m : score.marks) {
    if (m.ray < 0 || m.ray >= static_cast<int>(geometry.rays().size())) continue;
    const std::optional<cv::Point> p =
        at(geometry.rays()[static_cast<std::size_t>(m.ray)].angle_rad, m.range_m);
    if (!p) continue;
    const int s = r + 3;
    if (m.what == EvalMark::What::kMissed) {
      for (const cv::Scalar& c : {cv::Scalar(0, 0, 0), cv::Scalar(40, 40, 255)}) {
        const int th = c[2] == 0 ? 4 : 2;
        cv::line(left, *p + cv::Point(-s, -s), *p + cv::Point(s, s), c, th, cv::LINE_AA);
        cv::line(left, *p + cv::Point(-s, s), *p + cv::Point(s, -s), c, th, cv::LINE_AA);
      }
    } else {
      const cv::Scalar c = m.what == EvalMark::What::kLineAsObstacle ? cv::Scalar(0, 230, 255)
                                                                     : cv::Scalar(255, 80, 255);
      cv::circle(left, *p, s + 1, cv::Scalar(0, 0, 0), 4, cv::LINE_AA);
      cv::circle(left, *p, s + 1, c, 2, cv::LINE_AA);
    }
  }
  // Legends and captions.
  auto caption = [](cv::Mat& panel, const std::string& text) {
    internal::drawLabel(panel, text, cv::Point(6, panel.rows - 8), 0.5);
  };
  caption(left, "vision (x missed, o false, yellow o: a line)");
  caption(middle, "classified");
  caption(right, "truth");
  std::vector<std::pair<std::string, std::array<std::uint8_t, 3>>> legend;
  for (int i = 0; i < kNumTruthKinds; ++i)
    if (kinds[i])
      legend.emplace_back(truthKindName(static_cast<TruthKind>(i)),
                          truthKindColour(static_cast<TruthKind>(i)));
  internal::drawLegend(right, legend);
  const int h = std::max({left.rows, middle.rows, right.rows});
  auto padded = [&](const cv::Mat& m) {
    cv::Mat out(h, m.cols, m.type(), cv::Scalar(30, 30, 30));
    m.copyTo(out(cv::Rect(0, 0, m.cols, m.rows)));
    return out;
  };
  cv::Mat row;
  cv::hconcat(std::vector<cv::Mat>{padded(left), padded(middle), padded(right)}, row);
  cv::Mat canvas(row.rows + 28, row.cols, row.type(), cv::Scalar(30, 30, 30));
  row.copyTo(canvas(cv::Rect(0, 28, row.cols, row.rows)));
  char head[256];
  std::snprintf(head, sizeof head,
                "%s: %d of %d objects found, %d false obstacle rays (%d lines), %d rays in view",
                score.name.c_str(), score.found, score.objects, score.false_obstacle_rays,
                score.lines_as_obstacles, score.rays_in_view);
  internal::drawLabel(canvas, head, cv::Point(8, 20), 0.55);
  return internal::rgbFromBgr(canvas);
}

}  // namespace vsonar::io
