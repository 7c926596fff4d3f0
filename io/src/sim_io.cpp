#include "vsonar/io/sim_io.hpp"

#include <algorithm>
#include <cmath>

#include "cv_image.hpp"
#include "json_util.hpp"

namespace vsonar::io {

using internal::Json;
using internal::round4;

namespace {

cv::Scalar bgrOf(const Eigen::Vector3d& rgb) { return cv::Scalar(rgb.z(), rgb.y(), rgb.x()); }

}  // namespace

RgbImage drawPath(const sim::ClosedLoop& loop, double ppm) {
  const sim::Scene& scene = loop.world().scene;
  // Bounds: the floor's extent (or the path) plus a margin.
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const Eigen::Vector2d& p : scene.floor_extent) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  for (const Eigen::Vector3d& p : loop.path()) {
    lo = lo.cwiseMin(p.head<2>());
    hi = hi.cwiseMax(p.head<2>());
  }
  lo -= Eigen::Vector2d(0.3, 0.3);
  hi += Eigen::Vector2d(0.3, 0.3);
  const int w = static_cast<int>(std::ceil((hi.x() - lo.x()) * ppm));
  const int h = static_cast<int>(std::ceil((hi.y() - lo.y()) * ppm));
  constexpr int kShift = 4;
  constexpr double kSub = 1 << kShift;
  // World x to the right, y up.
  auto px = [&](const Eigen::Vector2d& p) {
    return cv::Point(static_cast<int>(std::lround((p.x() - lo.x()) * ppm * kSub)),
                     static_cast<int>(std::lround((hi.y() - p.y()) * ppm * kSub)));
  };
  cv::Mat canvas(h, w, CV_8UC3, bgrOf(scene.outside.rgb));
  auto poly = [&](const std::vector<Eigen::Vector2d>& pts, const cv::Scalar& c) {
    std::vector<cv::Point> q;
    for (const Eigen::Vector2d& p : pts) q.push_back(px(p));
    cv::fillPoly(canvas, std::vector<std::vector<cv::Point>>{q}, c, cv::LINE_AA, kShift);
  };
  if (!scene.floor_extent.empty()) poly(scene.floor_extent, bgrOf(scene.floor.rgb));
  for (const sim::FloorRegion& r : scene.regions) poly(r.polygon, bgrOf(r.surface.rgb));
  auto rotated = [](const Eigen::Vector2d& c, const Eigen::Vector2d& half, double yaw) {
    const double cs = std::cos(yaw), sn = std::sin(yaw);
    std::vector<Eigen::Vector2d> out;
    for (const Eigen::Vector2d& k :
         {Eigen::Vector2d(half.x(), half.y()), Eigen::Vector2d(-half.x(), half.y()),
          Eigen::Vector2d(-half.x(), -half.y()), Eigen::Vector2d(half.x(), -half.y())})
      out.push_back(c + Eigen::Vector2d(cs * k.x() - sn * k.y(), sn * k.x() + cs * k.y()));
    return out;
  };
  for (const sim::Box& b : scene.boxes) {
    const std::vector<Eigen::Vector2d> pts = rotated(b.centre, b.size.head<2>() / 2, b.yaw);
    poly(pts, bgrOf(b.surface.rgb));
    std::vector<cv::Point> q;
    for (const Eigen::Vector2d& p : pts) q.push_back(px(p));
    cv::polylines(canvas, q, true, cv::Scalar(20, 20, 20), 1, cv::LINE_AA, kShift);
  }
  for (const sim::Cylinder& c : scene.cylinders) {
    cv::circle(canvas, px(c.centre), static_cast<int>(c.radius * ppm * kSub), bgrOf(c.surface.rgb),
               cv::FILLED, cv::LINE_AA, kShift);
    cv::circle(canvas, px(c.centre), static_cast<int>(c.radius * ppm * kSub),
               cv::Scalar(20, 20, 20), 1, cv::LINE_AA, kShift);
  }
  for (const sim::Sphere& s : scene.spheres) {
    cv::circle(canvas, px(s.centre.head<2>()), static_cast<int>(s.radius * ppm * kSub),
               bgrOf(s.surface.rgb), cv::FILLED, cv::LINE_AA, kShift);
  }
  // The path, darkening from start to end, the arrow at its end.
  const std::vector<Eigen::Vector3d>& path = loop.path();
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double f = static_cast<double>(i) / path.size();
    const cv::Scalar c(40 + 160 * (1 - f), 40 + 160 * (1 - f), 255);
    cv::line(canvas, px(path[i - 1].head<2>()), px(path[i].head<2>()), c, 2, cv::LINE_AA, kShift);
  }
  if (!path.empty()) {
    const Eigen::Vector3d& e = path.back();
    const Eigen::Vector2d d(std::cos(e.z()), std::sin(e.z())), n(-d.y(), d.x());
    const Eigen::Vector2d tip = e.head<2>() + 0.15 * d;
    std::vector<cv::Point> arrow = {px(tip), px(e.head<2>() - 0.05 * d + 0.07 * n),
                                    px(e.head<2>() - 0.05 * d - 0.07 * n)};
    cv::fillConvexPoly(canvas, arrow, cv::Scalar(30, 30, 200), cv::LINE_AA, kShift);
    const Eigen::Vector2d s = path.front().head<2>();
    cv::circle(canvas, px(s), static_cast<int>(0.04 * ppm * kSub), cv::Scalar(30, 30, 200), 2,
               cv::LINE_AA, kShift);
  }
  for (const Eigen::Vector2d& c : loop.collisionPoints()) {
    const int r = static_cast<int>(0.06 * ppm * kSub);
    const cv::Point p = px(c);
    cv::line(canvas, p - cv::Point(r, r), p + cv::Point(r, r), cv::Scalar(0, 0, 255), 3,
             cv::LINE_AA, kShift);
    cv::line(canvas, p - cv::Point(r, -r), p + cv::Point(r, -r), cv::Scalar(0, 0, 255), 3,
             cv::LINE_AA, kShift);
  }
  const sim::RunMetrics m = loop.metrics();
  char caption[160];
  std::snprintf(caption, sizeof caption, "%.0f s  %.1f m  coverage %.0f%%  collisions %d",
                m.seconds, m.distance_m, 100 * m.coverage, m.collisions);
  internal::drawLabel(canvas, caption, cv::Point(8, h - 10), 0.5);
  return internal::rgbFromBgr(canvas);
}

namespace {

Json metricsObject(const sim::RunMetrics& m) {
  Json j;
  j["seed"] = m.seed;
  j["seconds"] = round4(m.seconds);
  j["collisions"] = m.collisions;
  j["time_to_first_collision_s"] =
      m.time_to_first_collision_s < 0 ? Json(nullptr) : Json(round4(m.time_to_first_collision_s));
  j["coverage"] = round4(m.coverage);
  j["distance_m"] = round4(m.distance_m);
  j["mean_speed_mps"] = round4(m.mean_speed_mps);
  j["min_clearance_m"] = round4(m.min_clearance_m);
  j["range_error_median_m"] = round4(m.range_error_median_m);
  j["range_error_p95_m"] = round4(m.range_error_p95_m);
  j["range_samples"] = m.range_samples;
  j["frames"] = m.frames;
  j["vision_us_per_frame"] = round4(m.vision_us_per_frame);
  j["model_us_per_frame"] = round4(m.model_us_per_frame);
  j["final_odometry_error_m"] = round4(m.final_odometry_error_m);
  return j;
}

}  // namespace

std::string metricsJson(const sim::RunMetrics& m) { return metricsObject(m).dump(2) + "\n"; }

std::string summaryJson(const std::vector<sim::RunMetrics>& runs) {
  Json root;
  Json list = Json::array();
  int collisions = 0, with_collision = 0;
  double coverage = 0.0;
  std::vector<double> medians;
  for (const sim::RunMetrics& m : runs) {
    list.push_back(metricsObject(m));
    collisions += m.collisions;
    with_collision += m.collisions > 0;
    coverage += m.coverage;
    if (m.range_samples > 0) medians.push_back(m.range_error_median_m);
  }
  std::sort(medians.begin(), medians.end());
  root["runs"] = list;
  Json a;
  a["runs"] = runs.size();
  a["collisions_total"] = collisions;
  a["runs_with_collision"] = with_collision;
  a["coverage_mean"] = runs.empty() ? 0.0 : round4(coverage / runs.size());
  a["range_error_median_m"] = medians.empty() ? 0.0 : round4(medians[medians.size() / 2]);
  root["aggregate"] = a;
  return root.dump(2) + "\n";
}

}  // namespace vsonar::io
