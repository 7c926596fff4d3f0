#include "vsonar/evaluation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace vsonar {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 6.28318530717958647692;

constexpr const char* kKindNames[kNumTruthKinds] = {"wall", "obstacle", "robot",
                                                    "ball", "tape",     "line"};

bool sameAngle(double a, double b) {
  const double d = std::remainder(a - b, kTwoPi);
  return std::abs(d) < 1e-6;
}

bool contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// Median and 95th percentile of `v` (sorted in place), as the closed loop's metrics.
void percentiles(std::vector<double>& v, double& median, double& p95) {
  median = p95 = 0.0;
  if (v.empty()) return;
  std::sort(v.begin(), v.end());
  median = v[v.size() / 2];
  p95 = v[std::min(v.size() - 1, static_cast<std::size_t>(0.95 * static_cast<double>(v.size())))];
}

}  // namespace

const char* truthKindName(TruthKind kind) { return kKindNames[static_cast<int>(kind)]; }

std::optional<TruthKind> parseTruthKind(const std::string& name) {
  for (int i = 0; i < kNumTruthKinds; ++i) {
    if (name == kKindNames[i]) return static_cast<TruthKind>(i);
  }
  return std::nullopt;
}

TruthKind truthKindOfType(const std::string& type) {
  if (type == "wall") return TruthKind::kWall;
  if (type.find("robot") != std::string::npos) return TruthKind::kRobot;
  if (type == "ball") return TruthKind::kBall;
  if (type == "stripe" || type == "line") return TruthKind::kLine;
  if (type == "tape") return TruthKind::kTape;
  return TruthKind::kObstacle;
}

SceneTruth truthFromLabels(const ScanGeometry& geometry, const std::uint8_t* labels,
                           std::ptrdiff_t stride, const ColorOptions& colors,
                           const ObjectOptions& objects) {
  const std::size_t num_classes = colors.classes.size();
  std::vector<std::uint8_t> role(256, 2);  // 0 floor, 1 ignored (a line), 2 an obstacle
  for (const std::string& f : objects.floor_classes) {
    if (const int id = classId(colors, f); id >= 0) role[static_cast<std::size_t>(id)] = 0;
  }
  for (const std::string& c : objects.ignore_classes) {
    if (const int id = classId(colors, c); id >= 0) role[static_cast<std::size_t>(id)] = 1;
  }
  SceneTruth truth;
  for (const ScanRay& ray : geometry.rays()) {
    RayTruth rt;
    rt.angle_rad = ray.angle_rad;
    rt.in_view = ray.in_view;
    if (ray.in_view) {
      rt.visible_start_m = ray.near_m;
      rt.visible_end_m = ray.far_m;
      const ScanPixel* px = geometry.pixels(ray);
      bool have_line = false;
      for (std::uint32_t i = 0; i < ray.num_pixels; ++i) {
        const std::uint8_t id = labels[static_cast<std::ptrdiff_t>(px[i].v) * stride + px[i].u];
        const std::uint8_t r = role[id];
        if (r == 0 || (r == 1 && have_line)) continue;
        TruthObject t;
        t.color_class = id < num_classes ? colors.classes[id].name : "unlabelled";
        t.type = t.color_class;
        t.kind = r == 1 ? TruthKind::kLine : TruthKind::kObstacle;
        t.range_m = geometry.rangeBefore(ray, i);
        t.near_edge = i == 0;
        rt.objects.push_back(t);
        if (r == 1) {
          have_line = true;
          continue;
        }
        rt.visible_end_m = t.range_m;
        break;
      }
    }
    truth.rays.push_back(std::move(rt));
  }
  return truth;
}

Status EvalOptions::validate() const {
  if (!(match_tolerance > 0.0 && match_tolerance < 1.0))
    return Error{"eval: match_tolerance must be in (0, 1)"};
  if (!(false_below > 0.0 && false_below <= 1.0))
    return Error{"eval: false_below must be in (0, 1]"};
  return okStatus();
}

Result<Scorer> Scorer::create(const Config& config, const EvalOptions& options) {
  if (Status s = options.validate(); !s) return Error{s.error()};
  Scorer scorer;
  scorer.options_ = options;
  for (const ObjectRule& r : config.objects.types) {
    scorer.type_names_.push_back(r.name);
    scorer.obstacle_type_.push_back(r.occludes);
  }
  scorer.ignore_classes_ = config.objects.ignore_classes;
  for (const ColorClass& c : config.colors.classes) scorer.class_names_.push_back(c.name);
  return scorer;
}

bool Scorer::lineLike(const TruthObject& t) const {
  return t.kind == TruthKind::kLine ||
         (t.kind == TruthKind::kTape && contains(ignore_classes_, t.color_class));
}

namespace {

// The class of most of the scan pixels i..i+2 of `ray` that exist (no two
// alike: the nearest pixel's), from the ray's runs; -1 when pixel i has none.
int classAround(const ScanRay& ray, const Run* runs, std::uint32_t n, std::uint32_t i) {
  std::array<int, 3> ids{-1, -1, -1};
  std::uint32_t j = 0;
  for (std::uint32_t p = i; p < std::min<std::uint32_t>(i + 3, ray.num_pixels); ++p) {
    while (j < n && runs[j].first + runs[j].count <= p) ++j;
    if (j < n && runs[j].first <= p) ids[p - i] = runs[j].class_id;
  }
  if (ids[1] >= 0 && ids[1] == ids[2] && ids[0] != ids[1]) return ids[1];
  return ids[0];
}

}  // namespace

SceneScore Scorer::score(const std::string& name, const ScanGeometry& geometry,
                         const VisionFrame& frame, const SceneTruth& truth,
                         const ScanRuns* runs) const {
  SceneScore s;
  s.name = name;
  const double tol = options_.match_tolerance;
  // Whether a report (range, at the near edge or not) lies at a truth object.
  // A near-edge report is an upper bound: it finds what is not farther than
  // range / (1 − tol), exactly where it stops being a false obstacle.
  auto at = [tol](double range, bool edge, const TruthObject& t) {
    if (edge) return t.range_m * (1.0 - tol) <= range;
    if (t.near_edge) return range <= t.range_m * (1.0 + tol);
    return std::abs(range - t.range_m) <= tol * t.range_m;
  };
  const PlacedCamera& camera = geometry.camera();
  // A frame of the config this scorer was made for: one detection per type.
  const int num_types = std::min(frame.numTypes(), static_cast<int>(obstacle_type_.size()));
  for (const RayTruth& rt : truth.rays) {
    if (!rt.in_view) continue;
    int k = -1;
    for (int i = 0; i < frame.numRays(); ++i) {
      if (sameAngle(frame.ray(i).angle_rad, rt.angle_rad)) {
        k = i;
        break;
      }
    }
    if (k < 0) continue;
    ++s.rays_in_view;
    const double c = std::cos(rt.angle_rad), sn = std::sin(rt.angle_rad);
    auto pixelOf = [&](double range) { return camera.pointToPixel({range * c, range * sn, 0.0}); };
    // The detection of any type (obstacles only, if asked) nearest in range to t
    // among those at it; -1 for none.
    auto closestAt = [&](const TruthObject& t, bool obstacles_only) {
      int best = -1;
      double best_err = kInf;
      for (int type = 0; type < num_types; ++type) {
        const Detection& d = frame.at(k, type);
        if (!d.valid || (obstacles_only && !obstacle_type_[static_cast<std::size_t>(type)]))
          continue;
        if (!at(d.range_m, d.at_near_edge, t)) continue;
        const double err = std::abs(d.range_m - t.range_m);
        if (err < best_err) {
          best_err = err;
          best = type;
        }
      }
      return best;
    };
    double nearest_object = kInf;
    for (const TruthObject& t : rt.objects) {
      if (!t.seen) continue;
      if (lineLike(t)) {
        const int type = closestAt(t, false);
        ++s.confusion["line"][type < 0 ? "none" : type_names_[static_cast<std::size_t>(type)]];
        continue;
      }
      nearest_object = std::min(nearest_object, t.range_m);
      KindScore& kind = s.by_kind[static_cast<std::size_t>(t.kind)];
      ++s.objects;
      ++kind.objects;
      const int type = closestAt(t, true);
      if (type < 0) {
        ++s.confusion[truthKindName(t.kind)]["none"];
        if (runs != nullptr && k < runs->numRays()) {
          // The object's first pixel: the first wholly beyond its near boundary
          // (the one the boundary crosses is mixed).
          const ScanRay& ray = geometry.rays()[static_cast<std::size_t>(k)];
          std::uint32_t i = 0;
          while (i < ray.num_pixels && geometry.rangeBefore(ray, i) < t.range_m) ++i;
          std::string seen = "beyond_scan";  // it begins past the last scan pixel
          if (i < ray.num_pixels) {
            const int id = classAround(ray, runs->runs(k), runs->numRuns(k), i);
            seen = id >= 0 && static_cast<std::size_t>(id) < class_names_.size()
                       ? class_names_[static_cast<std::size_t>(id)]
                       : "unclassified";
          }
          ++s.missed_seen_as[truthKindName(t.kind)][seen];
        }
        s.marks.push_back(
            {EvalMark::What::kMissed, k, rt.angle_rad, t.range_m, truthKindName(t.kind), false});
        continue;
      }
      ++s.found;
      ++kind.found;
      ++s.confusion[truthKindName(t.kind)][type_names_[static_cast<std::size_t>(type)]];
      const Detection& d = frame.at(k, type);
      if (d.at_near_edge || t.near_edge) continue;
      s.errors_rel.push_back(std::abs(d.range_m - t.range_m) / t.range_m);
      const std::optional<Eigen::Vector2d> a = pixelOf(t.range_m), b = pixelOf(d.range_m);
      if (a && b) s.errors_px.push_back((*a - *b).norm());
    }
    // The nearest reported obstacle, and whether it is closer than anything there.
    int nearest = -1;
    for (int type = 0; type < num_types; ++type) {
      const Detection& d = frame.at(k, type);
      if (!d.valid || !obstacle_type_[static_cast<std::size_t>(type)]) continue;
      if (nearest < 0 || d.range_m < frame.at(k, nearest).range_m) nearest = type;
    }
    if (nearest < 0) continue;
    const Detection& d = frame.at(k, nearest);
    if (!(d.range_m < options_.false_below * nearest_object)) continue;
    ++s.false_obstacle_rays;
    const std::string& reported = type_names_[static_cast<std::size_t>(nearest)];
    const bool on_line = std::any_of(rt.objects.begin(), rt.objects.end(), [&](const auto& t) {
      return t.seen && lineLike(t) && at(d.range_m, d.at_near_edge, t);
    });
    if (on_line) {
      ++s.lines_as_obstacles;
      s.marks.push_back(
          {EvalMark::What::kLineAsObstacle, k, rt.angle_rad, d.range_m, reported, d.at_near_edge});
    } else {
      ++s.confusion["floor"][reported];
      s.marks.push_back(
          {EvalMark::What::kFalseObstacle, k, rt.angle_rad, d.range_m, reported, d.at_near_edge});
    }
  }
  return s;
}

EvalSummary summarize(const std::vector<SceneScore>& scenes) {
  EvalSummary out;
  out.scenes = static_cast<int>(scenes.size());
  std::vector<double> px, rel;
  for (const SceneScore& s : scenes) {
    out.rays_in_view += s.rays_in_view;
    out.objects += s.objects;
    out.found += s.found;
    out.false_obstacle_rays += s.false_obstacle_rays;
    out.lines_as_obstacles += s.lines_as_obstacles;
    for (int i = 0; i < kNumTruthKinds; ++i) {
      out.by_kind[static_cast<std::size_t>(i)].objects +=
          s.by_kind[static_cast<std::size_t>(i)].objects;
      out.by_kind[static_cast<std::size_t>(i)].found +=
          s.by_kind[static_cast<std::size_t>(i)].found;
    }
    px.insert(px.end(), s.errors_px.begin(), s.errors_px.end());
    rel.insert(rel.end(), s.errors_rel.begin(), s.errors_rel.end());
    for (const auto& [kind, row] : s.confusion) {
      for (const auto& [type, n] : row) out.confusion[kind][type] += n;
    }
    for (const auto& [kind, row] : s.missed_seen_as) {
      for (const auto& [cls, n] : row) out.missed_seen_as[kind][cls] += n;
    }
  }
  out.recall = out.objects > 0 ? static_cast<double>(out.found) / out.objects : 0.0;
  out.false_obstacle_rate =
      out.rays_in_view > 0 ? static_cast<double>(out.false_obstacle_rays) / out.rays_in_view : 0.0;
  out.range_samples = static_cast<int>(rel.size());
  percentiles(px, out.range_error_median_px, out.range_error_p95_px);
  percentiles(rel, out.range_error_median_rel, out.range_error_p95_rel);
  out.worst.resize(scenes.size());
  std::iota(out.worst.begin(), out.worst.end(), 0);
  std::stable_sort(out.worst.begin(), out.worst.end(), [&](int a, int b) {
    const SceneScore& x = scenes[static_cast<std::size_t>(a)];
    const SceneScore& y = scenes[static_cast<std::size_t>(b)];
    if (x.errors() != y.errors()) return x.errors() > y.errors();
    return x.name < y.name;
  });
  return out;
}

}  // namespace vsonar
