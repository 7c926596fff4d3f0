#include "vsonar/io/run_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "cv_image.hpp"
#include "json_util.hpp"
#include "vsonar/angles.hpp"

namespace vsonar::io {

using internal::Json;
using internal::number;
using internal::round4;
using internal::round6;

RunRecord frameRecord(const VisualSonar& sonar, int frame, double t, std::string name,
                      std::vector<double>& scan) {
  RunRecord record;
  record.frame = frame;
  record.t = t;
  record.name = std::move(name);
  if (sonar.lastFrameHadVision()) {
    record.vision = true;
    const VisionFrame& vision = sonar.vision();
    for (int k = 0; k < vision.numRays(); ++k) {
      record.rays_in_view += vision.ray(k).in_view;
      for (int i = 0; i < vision.numTypes(); ++i) record.detections += vision.at(k, i).valid;
    }
  }
  sonar.scan(sonar.avoidMask(), scan);
  record.scan = &scan;
  record.command = sonar.command(t);
  record.model = &sonar.model();
  const OdometryTracker& tracker = sonar.odometry();
  record.has_odometry = tracker.started();
  record.odom_x_m = tracker.lastX();
  record.odom_y_m = tracker.lastY();
  record.odom_theta_rad = tracker.lastTheta();
  return record;
}

std::string sonarWarningText(const SonarWarning& w, const std::string& frame_name,
                             const std::string& odometry_name) {
  if (w.kind == SonarWarning::Kind::kOdometry) {
    return odometry_name + ":" + std::to_string(w.id) + ": t = " + std::to_string(w.t) + ": " +
           describe(w.event);
  }
  return frame_name + ": " + w.text;
}

std::string runJsonLine(const RunRecord& r, const ObjectOptions& objects) {
  Json j;
  j["frame"] = r.frame;
  j["t"] = round6(r.t);
  j["name"] = r.name;
  j["vision"] = r.vision;
  j["rays_in_view"] = r.rays_in_view;
  j["detections"] = r.detections;
  if (r.has_odometry) {
    j["odometry"] = {{"x_m", round4(r.odom_x_m)},
                     {"y_m", round4(r.odom_y_m)},
                     {"theta_rad", round6(r.odom_theta_rad)}};
  } else {
    j["odometry"] = nullptr;
  }
  const double inc = r.model ? r.model->angleIncrementRad() : 0.0;
  Json ranges = Json::array();
  if (r.scan) {
    for (double v : *r.scan) ranges.push_back(number(std::isfinite(v) ? round4(v) : v));
  }
  j["scan"] = {{"angle_min_rad", 0.0}, {"angle_increment_rad", round6(inc)}, {"ranges", ranges}};
  j["command"] = {{"forward_mps", round4(r.command.forward_mps)},
                  {"turn_rad_s", round4(r.command.turn_rad_s)},
                  {"speed_fraction", round4(r.command.speed_fraction)},
                  {"backing_up", r.command.backing_up}};
  Json model = Json::object();
  if (r.model) {
    for (int t = 0; t < r.model->numTypes(); ++t) {
      Json points = Json::array();
      for (int k = 0; k < r.model->numAngles(); ++k) {
        const ModelPoint p = r.model->at(k, t);
        if (!p.valid) continue;
        points.push_back({round6(k * inc), round4(p.x_m), round4(p.y_m), round6(p.last_seen_s)});
      }
      if (!points.empty()) model[objects.types[static_cast<std::size_t>(t)].name] = points;
    }
  }
  j["model"] = model;
  if (!r.warnings.empty()) j["warnings"] = r.warnings;
  return j.dump();
}

namespace {

// The model picture's colours (BGR).
const cv::Scalar kBackground(38, 38, 38), kRing(95, 95, 95), kView(60, 110, 120);
// Sub-pixel drawing: OpenCV coordinates with kShift fractional bits.
constexpr int kShift = 4;
constexpr double kSub = 1 << kShift;

// The radius that shows every remembered point and everything the camera
// sees, in whole 0.5 m rings (1 m at least).
double fittingRadius(const RadialModel& model, const VisionFrame* last_frame) {
  double radius = 1.0;
  for (int t = 0; t < model.numTypes(); ++t) {
    for (int k = 0; k < model.numAngles(); ++k) {
      const ModelPoint p = model.at(k, t);
      if (p.valid) radius = std::max(radius, p.range());
    }
  }
  if (last_frame) {
    for (int k = 0; k < last_frame->numRays(); ++k) {
      const RayResult& ray = last_frame->ray(k);
      if (ray.in_view && std::isfinite(ray.visible_end_m))
        radius = std::max(radius, ray.visible_end_m);
    }
  }
  return std::ceil(radius / 0.5 + 0.05) * 0.5;
}

// The square canvas with the robot at its centre, `radius` metres to its edges.
struct ModelCanvas {
  ModelCanvas(int size, double radius_m)
      : canvas(size, size, CV_8UC3, kBackground),
        radius(radius_m),
        scale((size / 2.0 - 12.0) / radius_m),
        centre(size / 2.0, size / 2.0) {}

  // Robot frame (x forward, y left) to pixels: forward up, left to the left.
  cv::Point2d px(double x, double y) const {
    return cv::Point2d(centre.x - y * scale, centre.y - x * scale);
  }
  // The same in sub-pixel coordinates (kShift fractional bits).
  cv::Point ipx(double x, double y) const {
    const cv::Point2d p = px(x, y);
    return cv::Point(static_cast<int>(std::lround(p.x * kSub)),
                     static_cast<int>(std::lround(p.y * kSub)));
  }

  cv::Mat canvas;
  double radius;
  double scale;  // pixels per metre
  cv::Point2d centre;
};

// What the camera sees now: the visible part of every ray in view, shaded,
// and the field of view's edges, where rays in view meet rays out of view.
void drawView(ModelCanvas& m, const VisionFrame& last_frame, double inc) {
  cv::Mat& canvas = m.canvas;
  cv::Mat shade = canvas.clone();
  for (int k = 0; k < last_frame.numRays(); ++k) {
    const RayResult& ray = last_frame.ray(k);
    if (!ray.in_view || !std::isfinite(ray.visible_start_m)) continue;
    const double a = ray.angle_rad, s = ray.visible_start_m;
    const double e = std::isfinite(ray.visible_end_m) ? ray.visible_end_m : m.radius;
    std::vector<cv::Point> wedge;
    for (double b : {a - inc / 2, a + inc / 2})
      wedge.push_back(m.ipx(s * std::cos(b), s * std::sin(b)));
    for (double b : {a + inc / 2, a - inc / 2})
      wedge.push_back(m.ipx(e * std::cos(b), e * std::sin(b)));
    cv::fillConvexPoly(shade, wedge, kView, cv::LINE_AA, kShift);
  }
  cv::addWeighted(shade, 0.55, canvas, 0.45, 0.0, canvas);
  const int n = last_frame.numRays();
  for (int k = 0; k < n; ++k) {
    if (!last_frame.ray(k).in_view) continue;
    const double a = last_frame.ray(k).angle_rad;
    for (int side : {-1, 1}) {
      if (last_frame.ray(((k + side) % n + n) % n).in_view) continue;
      const double b = a + side * inc / 2;
      cv::line(canvas, m.ipx(0, 0), m.ipx(m.radius * std::cos(b), m.radius * std::sin(b)),
               cv::Scalar(120, 200, 220), 1, cv::LINE_AA, kShift);
    }
  }
}

// The rings' spacing: 0.5 m, or for a far view the least of 1, 2, 5 x 10^n m
// that draws at most 12 rings (a scan may reach any finite range).
double ringStep(double radius) {
  if (!std::isfinite(radius) || radius <= 10.0) return 0.5;
  const double step = std::pow(10.0, std::floor(std::log10(radius / 12.0)));
  for (double f : {1.0, 2.0, 5.0}) {
    if (radius / (f * step) <= 12.0) return f * step;
  }
  return 10.0 * step;
}

// "3 m", "20 km", "1e+06 km".
void formatMetres(char* out, std::size_t n, double m) {
  if (m < 1000.0) {
    std::snprintf(out, n, "%g m", m);
  } else {
    std::snprintf(out, n, "%g km", m / 1000.0);
  }
}

// Rings every 0.5 m (labelled every metre) or wider apart for a far view
// (each labelled), and the axes.
void drawRings(ModelCanvas& m) {
  cv::Mat& canvas = m.canvas;
  const double radius = m.radius;
  const double step = ringStep(radius);
  for (int i = 1; i <= 24 && i * step <= radius * (1 + 1e-12); ++i) {  // 20 at 0.5 m, 12 wider
    const double r = i * step;
    cv::circle(canvas, m.ipx(0, 0), static_cast<int>(std::lround(r * m.scale * kSub)), kRing, 1,
               cv::LINE_AA, kShift);
    if (step > 0.5 || i % 2 == 0) {
      char label[32];
      formatMetres(label, sizeof label, r);
      const cv::Point2d at = m.px(r * std::cos(-kPi / 4), r * std::sin(-kPi / 4));
      cv::putText(canvas, label, cv::Point(static_cast<int>(at.x) + 3, static_cast<int>(at.y) - 3),
                  cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(150, 150, 150), 1, cv::LINE_AA);
    }
  }
  cv::line(canvas, m.ipx(radius, 0), m.ipx(-radius, 0), kRing, 1, cv::LINE_AA, kShift);
  cv::line(canvas, m.ipx(0, radius), m.ipx(0, -radius), kRing, 1, cv::LINE_AA, kShift);
}

// The robot: its box, and an arrow forward.
void drawRobot(ModelCanvas& m, double length_m, double width_m) {
  const double hl = length_m / 2, hw = width_m / 2;
  std::vector<cv::Point> body = {m.ipx(hl, hw), m.ipx(hl, -hw), m.ipx(-hl, -hw), m.ipx(-hl, hw)};
  cv::fillConvexPoly(m.canvas, body, cv::Scalar(150, 150, 150), cv::LINE_AA, kShift);
  cv::polylines(m.canvas, body, true, cv::Scalar(230, 230, 230), 1, cv::LINE_AA, kShift);
  std::vector<cv::Point> nose = {m.ipx(hl + 0.06, 0), m.ipx(hl, 0.04), m.ipx(hl, -0.04)};
  cv::fillConvexPoly(m.canvas, nose, cv::Scalar(230, 230, 230), cv::LINE_AA, kShift);
}

// The remembered points in their type's colour, fading with age; returns
// which types have any, for the legend.
std::vector<bool> drawPoints(ModelCanvas& m, const RadialModel& model, const ObjectOptions& objects,
                             double time_s, double too_old_s, int size) {
  std::vector<bool> drawn(static_cast<std::size_t>(model.numTypes()), false);
  const int dot = std::max(3, size / 160);
  for (int t = 0; t < model.numTypes(); ++t) {
    const cv::Scalar c = internal::bgr(objects.types[static_cast<std::size_t>(t)].display_rgb);
    for (int k = 0; k < model.numAngles(); ++k) {
      const ModelPoint p = model.at(k, t);
      if (!p.valid) continue;
      drawn[static_cast<std::size_t>(t)] = true;
      const double age = std::clamp((time_s - p.last_seen_s) / too_old_s, 0.0, 1.0);
      const double keep = 1.0 - 0.7 * age;
      const cv::Scalar faded = c * keep + kBackground * (1.0 - keep);
      cv::circle(m.canvas, m.ipx(p.x_m, p.y_m), (dot + 1) * static_cast<int>(kSub),
                 cv::Scalar(0, 0, 0), cv::FILLED, cv::LINE_AA, kShift);
      cv::circle(m.canvas, m.ipx(p.x_m, p.y_m), dot * static_cast<int>(kSub), faded, cv::FILLED,
                 cv::LINE_AA, kShift);
    }
  }
  return drawn;
}

// The scan's non-finite ranges at the slices' angles, and the command.
void drawScanAndCommand(ModelCanvas& m, const RadialModel& model, const std::vector<double>* scan,
                        const WanderCommand* command) {
  if (scan != nullptr) {
    const double inc = model.angleIncrementRad();
    for (std::size_t k = 0; k < scan->size(); ++k) {
      const double r = (*scan)[k], a = static_cast<double>(k) * inc;
      const double c = std::cos(a), s = std::sin(a);
      if (std::isnan(r) || r == std::numeric_limits<double>::infinity()) {
        const double from = m.radius * 0.94;
        cv::line(m.canvas, m.ipx(from * c, from * s), m.ipx(m.radius * c, m.radius * s),
                 std::isnan(r) ? cv::Scalar(110, 110, 110) : cv::Scalar(110, 190, 110), 2,
                 cv::LINE_AA, kShift);
      } else if (r == -std::numeric_limits<double>::infinity()) {
        const double at = 0.16;
        cv::circle(m.canvas, m.ipx(at * c, at * s), 3 * static_cast<int>(kSub),
                   cv::Scalar(60, 60, 240), cv::FILLED, cv::LINE_AA, kShift);
      }
    }
  }
  if (command != nullptr) {
    // Where the command takes the robot in 2 s: an arc, then a dot.
    std::vector<cv::Point> arc{m.ipx(0, 0)};
    double x = 0, y = 0, th = 0;
    for (int i = 0; i < 20; ++i) {
      const double dt = 0.1;
      x += std::cos(th) * command->forward_mps * dt;
      y += std::sin(th) * command->forward_mps * dt;
      th += command->turn_rad_s * dt;
      arc.push_back(m.ipx(x, y));
    }
    cv::polylines(m.canvas, arc, false, cv::Scalar(250, 200, 90), 3, cv::LINE_AA, kShift);
    cv::circle(m.canvas, arc.back(), 4 * static_cast<int>(kSub), cv::Scalar(250, 200, 90),
               cv::FILLED, cv::LINE_AA, kShift);
  }
}

// Top right: how a point fades with age, and what the scan's marks mean.
void drawKey(cv::Mat& canvas, double too_old_s, bool scan, bool command) {
  // A small picture (a video's panel) has room beside the legend for the age only.
  const bool compact = canvas.cols < 480;
  if (compact) scan = command = false;
  const int right = canvas.cols - 8;
  int y = 16;
  char text[64];
  std::snprintf(text, sizeof text, compact ? "now .. %.3g s ago" : "seen now .. %.3g s ago",
                too_old_s);
  int base = 0;
  const int tw = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 0.4, 1, &base).width;
  const int bar = compact ? 36 : 60, x0 = right - tw - bar - 8;
  for (int i = 0; i < bar; ++i) {  // drawPoints' fading of a white point
    const double keep = 1.0 - 0.7 * i / (bar - 1.0);
    const cv::Scalar c = cv::Scalar(255, 255, 255) * keep + kBackground * (1.0 - keep);
    cv::line(canvas, cv::Point(x0 + i, y - 9), cv::Point(x0 + i, y), c, 1);
  }
  internal::drawLabel(canvas, text, cv::Point(right - tw, y), 0.4);
  y += 17;
  auto row = [&](const char* label, const cv::Scalar& c, bool dot) {
    const int w = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, 0.4, 1, &base).width;
    const int gx = right - w - 20;
    if (dot) {
      cv::circle(canvas, cv::Point(gx + 6, y - 4), 3, c, cv::FILLED, cv::LINE_AA);
    } else {
      cv::line(canvas, cv::Point(gx, y - 4), cv::Point(gx + 12, y - 4), c, 2, cv::LINE_AA);
    }
    internal::drawLabel(canvas, label, cv::Point(right - w, y), 0.4);
    y += 16;
  };
  if (scan) {
    row("scan +inf: seen clear", cv::Scalar(110, 190, 110), false);
    row("scan NaN: no knowledge", cv::Scalar(110, 110, 110), false);
    row("scan -inf: blocked at the edge", cv::Scalar(60, 60, 240), true);
  }
  if (command) row("command: where it goes in 2 s", cv::Scalar(250, 200, 90), false);
}

// The legend of the types drawn, and the time in the bottom corner.
void drawLegendAndCaption(cv::Mat& canvas, const ObjectOptions& objects,
                          const std::vector<bool>& drawn, double time_s, int size,
                          double ring_step_m) {
  std::vector<std::pair<std::string, std::array<std::uint8_t, 3>>> legend;
  for (std::size_t t = 0; t < objects.types.size() && t < drawn.size(); ++t) {
    if (drawn[t]) legend.emplace_back(objects.types[t].name, objects.types[t].display_rgb);
  }
  internal::drawLegend(canvas, legend);
  char step[32], caption[96];
  formatMetres(step, sizeof step, ring_step_m);
  std::snprintf(caption, sizeof caption, "t = %.2f s   rings %s", time_s, step);
  internal::drawLabel(canvas, caption, cv::Point(8, size - 10));
}

}  // namespace

RgbImage drawModel(const RadialModel& model, const ObjectOptions& objects, double time_s,
                   double too_old_s, const VisionFrame* last_frame, const ModelPictureOptions& o) {
  const int size = std::max(200, o.size_px);
  const double radius = o.radius_m > 0.0 ? o.radius_m : fittingRadius(model, last_frame);
  ModelCanvas m(size, radius);
  if (last_frame) drawView(m, *last_frame, model.angleIncrementRad());
  drawRings(m);
  drawRobot(m, o.robot_length_m, o.robot_width_m);
  const std::vector<bool> drawn = drawPoints(m, model, objects, time_s, too_old_s, size);
  drawScanAndCommand(m, model, o.scan, o.command);
  drawLegendAndCaption(m.canvas, objects, drawn, time_s, size, ringStep(m.radius));
  drawKey(m.canvas, too_old_s, o.scan != nullptr, o.command != nullptr);
  return internal::rgbFromBgr(m.canvas);
}

}  // namespace vsonar::io
