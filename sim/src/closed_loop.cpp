#include "vsonar/sim/closed_loop.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>

#include "training_frames.hpp"
#include "vsonar/angles.hpp"
#include "vsonar/behavior.hpp"
#include "vsonar/box.hpp"
#include "vsonar/training.hpp"

namespace vsonar::sim {
namespace {

constexpr double kCell = 0.1;      // coverage cells (m)
constexpr double kMoverGap = 0.1;  // movers stop this short of the robot (m)

Eigen::Vector2d rotate(const Eigen::Vector2d& v, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

// Signed distance from p to an oriented rectangle (centre, half sizes, yaw).
double boxDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& centre,
                   const Eigen::Vector2d& half, double yaw) {
  const Eigen::Vector2d q = rotate(p - centre, -yaw);
  return vsonar::boxDistance(q.x(), q.y(), half.x(), half.y());
}

// An oriented rectangle's corners.
std::array<Eigen::Vector2d, 4> corners(const Eigen::Vector2d& centre, const Eigen::Vector2d& half,
                                       double yaw) {
  return {centre + rotate({half.x(), half.y()}, yaw), centre + rotate({-half.x(), half.y()}, yaw),
          centre + rotate({-half.x(), -half.y()}, yaw),
          centre + rotate({half.x(), -half.y()}, yaw)};
}

// Signed distance between two oriented rectangles: apart, the distance of their
// closest points (for convex polygons one of them is a corner); overlapping,
// minus the least penetration over the separating axes (the edge normals).
double rectDistance(const Eigen::Vector2d& ca, const Eigen::Vector2d& ha, double ya,
                    const Eigen::Vector2d& cb, const Eigen::Vector2d& hb, double yb) {
  const std::array<Eigen::Vector2d, 4> a = corners(ca, ha, ya), b = corners(cb, hb, yb);
  const Eigen::Vector2d axes[4] = {rotate({1, 0}, ya), rotate({0, 1}, ya), rotate({1, 0}, yb),
                                   rotate({0, 1}, yb)};
  double penetration = 1e9;
  bool apart = false;
  for (const Eigen::Vector2d& axis : axes) {
    double a0 = 1e9, a1 = -1e9, b0 = 1e9, b1 = -1e9;
    for (int k = 0; k < 4; ++k) {
      a0 = std::min(a0, a[k].dot(axis));
      a1 = std::max(a1, a[k].dot(axis));
      b0 = std::min(b0, b[k].dot(axis));
      b1 = std::max(b1, b[k].dot(axis));
    }
    const double overlap = std::min(a1, b1) - std::max(a0, b0);
    if (overlap <= 0) apart = true;
    penetration = std::min(penetration, overlap);
  }
  if (!apart) return -penetration;
  double d = 1e9;
  for (int k = 0; k < 4; ++k) {
    d = std::min(d, boxDistance(a[k], cb, hb, yb));
    d = std::min(d, boxDistance(b[k], ca, ha, ya));
  }
  return d;
}

}  // namespace

Eigen::Isometry2d makePose(double x, double y, double yaw) {
  Eigen::Isometry2d T = Eigen::Isometry2d::Identity();
  T.translate(Eigen::Vector2d(x, y));
  T.rotate(yaw);
  return T;
}

double yawOf(const Eigen::Isometry2d& pose) {
  return std::atan2(pose.linear()(1, 0), pose.linear()(0, 0));
}

Eigen::Isometry3d worldTRobot(const Eigen::Isometry2d& pose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().topLeftCorner<2, 2>() = pose.linear();
  T.translation().head<2>() = pose.translation();
  return T;
}

std::vector<Obstacle> obstaclesOf(const Scene& scene, const std::vector<std::string>& avoid,
                                  double robot_height_m) {
  auto avoided = [&](const Surface& s) {
    return std::find(avoid.begin(), avoid.end(), s.object_type) != avoid.end();
  };
  std::vector<Obstacle> out;
  for (const Box& b : scene.boxes) {
    if (!avoided(b.surface) || b.z_min >= robot_height_m) continue;
    Obstacle o;
    o.box = static_cast<int>(&b - scene.boxes.data());
    o.shape = Obstacle::Shape::kBox;
    o.centre = b.centre;
    o.half = b.size.head<2>() / 2;
    o.yaw = b.yaw;
    o.type = b.surface.object_type;
    out.push_back(o);
  }
  for (const Cylinder& c : scene.cylinders) {
    if (!avoided(c.surface)) continue;
    Obstacle o;
    o.shape = Obstacle::Shape::kCircle;
    o.centre = c.centre;
    o.radius = c.radius;
    o.type = c.surface.object_type;
    out.push_back(o);
  }
  return out;
}

double clearance(const Obstacle& o, const Eigen::Isometry2d& pose, double length_m,
                 double width_m) {
  const Eigen::Vector2d centre = pose.translation(), half(length_m / 2, width_m / 2);
  const double yaw = yawOf(pose);
  if (o.shape == Obstacle::Shape::kCircle)
    return boxDistance(o.centre, centre, half, yaw) - o.radius;
  return rectDistance(centre, half, yaw, o.centre, o.half, o.yaw);
}

double separation(const Obstacle& a, const Obstacle& b) {
  using Shape = Obstacle::Shape;
  if (a.shape == Shape::kCircle && b.shape == Shape::kCircle)
    return (a.centre - b.centre).norm() - a.radius - b.radius;
  if (a.shape == Shape::kCircle) return boxDistance(a.centre, b.centre, b.half, b.yaw) - a.radius;
  if (b.shape == Shape::kCircle) return boxDistance(b.centre, a.centre, a.half, a.yaw) - b.radius;
  return rectDistance(a.centre, a.half, a.yaw, b.centre, b.half, b.yaw);
}

SimOptions SimOptions::plain() {
  SimOptions o;
  o.render = RenderOptions::plain();
  o.camera.auto_exposure = o.camera.auto_white_balance = false;
  o.light_changes.enabled = false;
  return o;
}

namespace {

std::vector<int> moverBoxes(const World& world) {
  std::vector<int> boxes;
  for (const Mover& m : world.movers) boxes.push_back(m.box);
  return boxes;
}

}  // namespace

Result<std::unique_ptr<ClosedLoop>> ClosedLoop::create(const Config& config,
                                                       const ColorTable& table, const World& world,
                                                       const SimOptions& options) {
  if (!(options.seconds > 0) || !(options.vision_hz > 0) || !(options.motion_hz > 0)) {
    return Error{"sim: seconds, vision_hz and motion_hz must be > 0"};
  }
  if (Status s = options.render.validate(); !s) return Error{s.error()};
  if (Status s = options.camera.validate(); !s) return Error{s.error()};
  if (Status s = options.light_changes.validate(); !s) return Error{s.error()};
  for (std::size_t i = 0; i < world.movers.size(); ++i) {
    const Mover& m = world.movers[i];
    const std::string name = "mover " + std::to_string(i) + ": ";
    if (m.box < 0 || m.box >= static_cast<int>(world.scene.boxes.size()))
      return Error{name + "its box " + std::to_string(m.box) + " is not in the scene"};
    if (m.waypoints.size() < 2) return Error{name + "needs at least 2 waypoints"};
    if (!(m.speed_mps > 0.0) || !std::isfinite(m.speed_mps))
      return Error{name + "speed_mps must be > 0"};
  }
  if (options.deliver_every_n_frames < 1 || !(options.deliver_latency_s >= 0.0) ||
      !std::isfinite(options.deliver_latency_s)) {
    return Error{"sim: deliver_every_n_frames must be >= 1 and deliver_latency_s >= 0"};
  }
  Result<VisualSonar> sonar = VisualSonar::create(config, table);
  if (!sonar) return Error{sonar.error()};
  VisionPipeline* pipeline = &sonar->pipeline();
  {
    // The scan geometry of the configured pose (found by processing a blank frame).
    const CameraModel& cam = pipeline->camera();
    const std::vector<std::uint8_t> blank(static_cast<std::size_t>(cam.width()) * cam.height() * 2,
                                          128);
    VisionFrame frame;
    const ImageView view{blank.data(), cam.width(), cam.height(), 2 * cam.width(),
                         PixelFormat::kYuyv};
    if (Status s = pipeline->process(view, pipeline->configuredPose(), frame); !s)
      return Error{s.error()};
  }
  if (pipeline->geometry().raysInView() == 0) {
    return Error{
        "the camera sees no floor: no scan ray of its pose meets the ground inside the image "
        "(tilt it down with camera.pose.rpy_deg, or lower scan.min_range_m)"};
  }
  std::unique_ptr<ClosedLoop> loop(
      new ClosedLoop(config, world, options, std::move(sonar).value()));
  for (const Obstacle& o : loop->obstacles_) {
    if (clearance(o, world.start, options.robot.length_m, options.robot.width_m) <= 0.0) {
      return Error{"the robot's start (" + std::to_string(world.start.translation().x()) + ", " +
                   std::to_string(world.start.translation().y()) + ") overlaps a " + o.type};
    }
  }
  return loop;
}

ClosedLoop::ClosedLoop(const Config& config, const World& world, const SimOptions& options,
                       VisualSonar sonar)
    : config_(config),
      world_(world),
      options_(options),
      sonar_(std::make_unique<VisualSonar>(std::move(sonar))),
      renderer_(sonar_->pipeline().camera()),
      lighting_(FloorLighting::build(world.scene, options.render, moverBoxes(world))),
      camera_(options.camera),
      light_schedule_(options.light_changes, options.seed, options.seconds),
      base_brightness_(world.scene.lighting.brightness),
      obstacles_(obstaclesOf(world.scene, config.behavior.avoid_types, options.robot.height_m)),
      rng_(options.seed),
      pose_(world.start),
      odom_(world.start) {
  avoid_mask_ = avoidTypeMask(config);
  body_mask_ =
      BodyMask(config.scan.body_mask, pipeline().camera().width(), pipeline().camera().height());
  if (world_.free_area.empty()) world_.free_area = world_.scene.floor_extent;
  // The movers start at their first waypoint, facing the second.
  std::vector<bool> moving(obstacles_.size(), false);
  for (const Mover& m : world_.movers) {
    MoverState st;
    Box& b = world_.scene.boxes[static_cast<std::size_t>(m.box)];
    b.centre = m.waypoints[0];
    const Eigen::Vector2d d = m.waypoints[1] - m.waypoints[0];
    b.yaw = std::atan2(d.y(), d.x());
    for (std::size_t k = 0; k < obstacles_.size(); ++k) {
      if (obstacles_[k].box != m.box) continue;
      st.obstacle = static_cast<int>(k);
      obstacles_[k].centre = b.centre;
      obstacles_[k].yaw = b.yaw;
      moving[k] = true;
    }
    movers_.push_back(st);
  }
  // Coverage cells: free floor (inside the free area, clear of every obstacle).
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const Eigen::Vector2d& p : world_.free_area) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (!world_.free_area.empty()) {
    grid_origin_ = lo;
    grid_w_ = static_cast<int>(std::ceil((hi.x() - lo.x()) / kCell));
    grid_h_ = static_cast<int>(std::ceil((hi.y() - lo.y()) / kCell));
    free_cell_.assign(static_cast<std::size_t>(grid_w_) * grid_h_, 0);
    visited_cell_.assign(free_cell_.size(), 0);
    for (int j = 0; j < grid_h_; ++j) {
      for (int i = 0; i < grid_w_; ++i) {
        const Eigen::Vector2d c = lo + Eigen::Vector2d((i + 0.5) * kCell, (j + 0.5) * kCell);
        free_cell_[static_cast<std::size_t>(j) * grid_w_ + i] = insidePolygon(world_.free_area, c);
      }
    }
    // Each standing obstacle clears the cells it covers (only those near it:
    // a large world may hold many).
    for (std::size_t k = 0; k < obstacles_.size(); ++k) {
      if (moving[k]) continue;  // where a mover walks is free floor
      const Obstacle& o = obstacles_[k];
      const double r = o.shape == Obstacle::Shape::kCircle ? o.radius : o.half.norm();
      const int i0 = std::max(0, static_cast<int>(std::floor((o.centre.x() - r - lo.x()) / kCell)));
      const int j0 = std::max(0, static_cast<int>(std::floor((o.centre.y() - r - lo.y()) / kCell)));
      const int i1 = std::min(grid_w_ - 1, static_cast<int>(std::ceil((o.centre.x() + r - lo.x()) / kCell)));
      const int j1 = std::min(grid_h_ - 1, static_cast<int>(std::ceil((o.centre.y() + r - lo.y()) / kCell)));
      for (int j = j0; j <= j1; ++j) {
        for (int i = i0; i <= i1; ++i) {
          const Eigen::Vector2d c = lo + Eigen::Vector2d((i + 0.5) * kCell, (j + 0.5) * kCell);
          const double d = o.shape == Obstacle::Shape::kCircle
                               ? (c - o.centre).norm() - o.radius
                               : boxDistance(c, o.centre, o.half, o.yaw);
          if (d <= 0.0) free_cell_[static_cast<std::size_t>(j) * grid_w_ + i] = 0;
        }
      }
    }
  }
  // Frames on their way to the sonar (deliver_latency_s): room for all of them.
  if (options_.deliver_latency_s > 0.0) {
    const auto n =
        static_cast<std::size_t>(std::ceil(options_.deliver_latency_s * options_.vision_hz /
                                           options_.deliver_every_n_frames) +
                                 2);
    in_flight_.resize(n);
    const std::size_t bytes =
        2 * static_cast<std::size_t>(pipeline().camera().width()) * pipeline().camera().height();
    for (InFlight& f : in_flight_) f.yuyv.reserve(bytes);
  }
  // The camera was on before the robot started: its exposure has settled on
  // the first view.
  if (options_.camera.auto_exposure || options_.camera.auto_white_balance) {
    const Result<PlacedCamera> placed =
        PlacedCamera::create(pipeline().camera(), worldTRobot(pose_) * robotTCamera(0.0));
    if (placed)
      camera_ = settledCamera(renderer_, world_.scene, *placed, options_.render, &lighting_,
                              options_.camera);
  }
  path_.push_back(pose_);
  min_clearance_m_ = clearanceAt(pose_);
  markCoverage();
}

Eigen::Isometry3d ClosedLoop::robotTCamera(double t) const {
  const RobotOptions& r = options_.robot;
  const double pan = r.head_pan_period_s > 0 ? degToRad(r.head_pan_amplitude_deg) *
                                                   std::sin(2 * kPi * t / r.head_pan_period_s)
                                             : 0.0;
  return Eigen::Isometry3d(Eigen::AngleAxisd(pan, Eigen::Vector3d::UnitZ())) *
         pipeline().configuredPose();
}

double ClosedLoop::clearanceAt(const Eigen::Isometry2d& pose) const {
  double d = 1e9;
  for (const Obstacle& o : obstacles_) {
    d = std::min(d, clearance(o, pose, options_.robot.length_m, options_.robot.width_m));
  }
  return d;
}

void ClosedLoop::markCoverage() {
  if (grid_w_ == 0) return;
  const double hl = options_.robot.length_m / 2, hw = options_.robot.width_m / 2;
  const Eigen::Vector2d centre = pose_.translation();
  const double yaw = yawOf(pose_);
  const double reach = std::hypot(hl, hw) + kCell;
  const int i0 = std::max(0, static_cast<int>((centre.x() - reach - grid_origin_.x()) / kCell));
  const int i1 =
      std::min(grid_w_ - 1, static_cast<int>((centre.x() + reach - grid_origin_.x()) / kCell));
  const int j0 = std::max(0, static_cast<int>((centre.y() - reach - grid_origin_.y()) / kCell));
  const int j1 =
      std::min(grid_h_ - 1, static_cast<int>((centre.y() + reach - grid_origin_.y()) / kCell));
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      const Eigen::Vector2d c =
          grid_origin_ + Eigen::Vector2d((i + 0.5) * kCell, (j + 0.5) * kCell);
      // Visited: some of the cell is under the footprint.
      if (rectDistance(c, {0.5 * kCell, 0.5 * kCell}, 0.0, centre, {hl, hw}, yaw) < 0.0)
        visited_cell_[static_cast<std::size_t>(j) * grid_w_ + i] = 1;
    }
  }
}

bool ClosedLoop::step() {
  const double tv = next_frame_ / options_.vision_hz, tm = next_motion_ / options_.motion_hz;
  const double t = std::min(tv, tm);
  if (t > options_.seconds) return false;
  t_ = t;
  if (!started_) {  // odometry starts where the robot does (the first frame, at 0, meets it)
    started_ = true;
    addOdometry(0.0);
  }
  deliverDue(t);
  if (tv < tm) {
    visionStep(tv);
    ++next_frame_;
  } else {
    motionStep(tm);
    ++next_motion_;
  }
  return true;
}

namespace {

// The pixels the pipeline reads at `g`: each scan pixel, its YUYV pair partner
// and its neighbours across the line (scan.smooth_px).
void markScanPixels(const ScanGeometry& g, std::vector<std::uint8_t>& needed) {
  const int w = g.layout().width, h = g.layout().height, s = g.smoothPx();
  for (const ScanRay& ray : g.rays()) {
    if (!ray.in_view) continue;
    for (std::uint32_t i = 0; i < ray.num_pixels; ++i) {
      const ScanPixel& px = g.pixels(ray)[i];
      for (int t = -s; t <= s; ++t) {
        const int u = std::clamp(px.u + t * ray.across_u, 0, w - 1);
        const int v = std::clamp(px.v + t * ray.across_v, 0, h - 1);
        const std::size_t row = static_cast<std::size_t>(v) * w;
        needed[row + u] = 1;
        needed[row + (u ^ 1)] = 1;
      }
    }
  }
}

// And what rules that walk across the lines (ObjectRule::min_across_m) read
// beyond them: as far across as each walk these runs may start can go. Marks
// in `extra` the pixels not yet in `needed`; returns whether there are any.
bool markWalks(const ScanGeometry& g, const ObjectIdentifier& objects, const ScanRuns& runs,
               const std::vector<std::uint8_t>& needed,
               std::vector<ObjectIdentifier::WalkStart>& starts,
               std::vector<std::uint8_t>& extra) {
  const int w = g.layout().width, h = g.layout().height;
  bool any = false;
  auto mark = [&](int u, int v) {
    const std::size_t i = static_cast<std::size_t>(v) * w + u;
    if (needed[i] || extra[i]) return;
    extra[i] = 1;
    any = true;
  };
  objects.walkStarts(g, runs, starts);
  for (const ObjectIdentifier::WalkStart& start : starts) {
    const ScanRay& ray = g.rays()[static_cast<std::size_t>(start.ray)];
    const ScanPixel& px = g.pixels(ray)[start.pixel];
    const int s = start.reach_px + g.smoothPx();
    for (int t = -s; t <= s; ++t) {
      const int u = px.u + t * ray.across_u, v = px.v + t * ray.across_v;
      if (u < 0 || v < 0 || u >= w || v >= h) continue;
      mark(u, v);
      mark(u ^ 1, v);
    }
  }
  return any;
}

}  // namespace

void ClosedLoop::visionStep(double t) {
  const Eigen::Isometry3d robot_T_camera = robotTCamera(t);
  const CameraModel& cam = pipeline().camera();
  const Eigen::Isometry3d world_T_camera = worldTRobot(pose_) * robot_T_camera;
  Result<PlacedCamera> placed = PlacedCamera::create(cam, world_T_camera);
  if (!placed) return;
  world_T_camera_ = world_T_camera;
  robot_T_camera_ = robot_T_camera;
  last_frame_s_ = t;
  RenderOptions ro = options_.render;
  ro.seed = options_.seed * 100003u + static_cast<unsigned>(next_frame_);
  camera_.apply(ro);
  last_exposure_ = ro.exposure;
  light_factor_ = light_schedule_.factor(t);
  world_.scene.lighting.brightness = base_brightness_ * light_factor_;
  // The pixels the pipeline will read: its scan lines at this pose (the same
  // geometry it computes) and each one's YUYV pair partner.
  last_partial_ = false;
  if (options_.render_what_vision_reads && !options_.external_drive) {
    const Result<PlacedCamera> robot_cam = PlacedCamera::create(cam, robot_T_camera);
    ImageLayout layout;
    layout.width = cam.width();
    layout.height = cam.height();
    layout.stride_bytes = 2 * static_cast<std::ptrdiff_t>(cam.width());
    layout.format = PixelFormat::kYuyv;
    if (robot_cam && computeScanGeometry(*robot_cam, pipeline().scanOptions(), layout, body_mask_,
                                         scan_geometry_)) {
      needed_.assign(static_cast<std::size_t>(cam.width()) * cam.height(), 0);
      markScanPixels(scan_geometry_, needed_);
      last_partial_ = true;
    }
  }
  RenderStats stats;
  renderer_.render(world_.scene, *placed, ro, rgb_, nullptr, {}, &lighting_, &stats,
                   last_partial_ ? &needed_ : nullptr);
  if (last_partial_) {
    // Walks across the lines start from scan pixels of some classes: those are
    // known now; render the rows they read too.
    rgbToYuyv(rgb_, cam.width(), cam.height(), yuyv_);
    const ImageView view{yuyv_.data(), cam.width(), cam.height(), 2 * cam.width(),
                         PixelFormat::kYuyv};
    walk_pixels_.assign(needed_.size(), 0);
    if (classifyScanLines(scan_geometry_, pipeline().table(), view, scan_runs_, false) &&
        markWalks(scan_geometry_, pipeline().objects(), scan_runs_, needed_, walk_starts_,
                  walk_pixels_)) {
      renderer_.render(world_.scene, *placed, ro, rgb_, nullptr, {}, &lighting_, nullptr,
                       &walk_pixels_);
    }
  }
  last_render_ = ro;
  last_camera_ = *placed;
  camera_.update(stats, 1.0 / options_.vision_hz);
  markMoversSeen(*placed);
  if (options_.external_drive) {
    ++frames_;
    return;
  }
  // Starvation: the sonar gets one frame in deliver_every_n_frames, each
  // deliver_latency_s after it was taken (with its own stamp).
  if (next_frame_ % options_.deliver_every_n_frames != 0) {
    ++frames_dropped_;
    return;
  }
  rgbToYuyv(rgb_, cam.width(), cam.height(), yuyv_);
  if (options_.deliver_latency_s <= 0.0) {
    deliverFrame(t, robot_T_camera, yuyv_, pose_, placed->position());
    return;
  }
  if (in_flight_count_ == in_flight_.size())
    ++frames_dropped_;  // cannot happen: sized for all
  else {
    InFlight& f = in_flight_[(in_flight_first_ + in_flight_count_) % in_flight_.size()];
    f.t = t;
    f.robot_T_camera = robot_T_camera;
    f.pose = pose_;
    f.camera_position = placed->position();
    f.yuyv.assign(yuyv_.begin(), yuyv_.end());
    ++in_flight_count_;
  }
}

void ClosedLoop::deliverDue(double now) {
  while (in_flight_count_ > 0) {
    const InFlight& f = in_flight_[in_flight_first_];
    if (f.t + options_.deliver_latency_s > now + 1e-9) break;
    deliverFrame(f.t, f.robot_T_camera, f.yuyv, f.pose, f.camera_position);
    in_flight_first_ = (in_flight_first_ + 1) % in_flight_.size();
    --in_flight_count_;
  }
}

void ClosedLoop::deliverFrame(double t, const Eigen::Isometry3d& robot_T_camera,
                              const std::vector<std::uint8_t>& yuyv, const Eigen::Isometry2d& pose,
                              const Eigen::Vector3d& camera_position) {
  const CameraModel& cam = pipeline().camera();
  const ImageView view{yuyv.data(), cam.width(), cam.height(), 2 * cam.width(), PixelFormat::kYuyv};
  const auto t0 = std::chrono::steady_clock::now();
  sonar_->addFrame(t, view, robot_T_camera);
  const auto t1 = std::chrono::steady_clock::now();
  if (observer_) observer_->onFrame(t, view, robot_T_camera, *sonar_);
  // What the loop reported (odometry jumps, refused frames): counted, the
  // first few kept for the summary.
  for (const SonarWarning& w : sonar_->warnings()) {
    ++warnings_;
    if (warning_texts_.size() < 5) warning_texts_.push_back(w.text);
  }
  sonar_->clearWarnings();
  if (!sonar_->lastFrameHadVision()) return;
  vision_us_ += std::chrono::duration<double, std::micro>(t1 - t0).count();
  ++frames_;
  // Range error against the truth (where the robot and camera were when the
  // frame was taken), for the detections of avoided types.
  const VisionFrame& vision = sonar_->vision();
  if (options_.truth_every_n_frames > 0 && frames_ % options_.truth_every_n_frames == 0) {
    for (int k = 0; k < vision.numRays(); ++k) {
      const RayResult& ray = vision.ray(k);
      if (!ray.in_view) continue;
      for (int i = 0; i < vision.numTypes(); ++i) {
        const Detection& d = vision.at(k, i);
        if (!d.valid || !((avoid_mask_ >> i) & 1u) || !std::isfinite(d.range_m)) continue;
        const std::optional<double> truth = trueRangeFrom(
            world_.scene, camera_position, pose.translation(), yawOf(pose) + ray.angle_rad,
            pipeline().objects().typeName(i), d.range_m + 0.5);
        if (truth) range_errors_.push_back(std::abs(d.range_m - *truth));
      }
    }
  }
}

void ClosedLoop::addOdometry(double t) {
  const Eigen::Vector2d p = odom_.translation();
  const double yaw = yawOf(odom_);
  sonar_->addOdometry(t, p.x(), p.y(), yaw);
  if (observer_) observer_->onOdometry(t, p.x(), p.y(), yaw);
}

void ClosedLoop::renderFullFrame() {
  if (!last_partial_ || !last_camera_.placed()) return;
  renderer_.render(world_.scene, last_camera_, last_render_, rgb_, nullptr, {}, &lighting_);
  last_partial_ = false;
}

void ClosedLoop::trueScan(std::vector<double>& out) const {
  const int n = model().numAngles();
  out.assign(static_cast<std::size_t>(n), std::numeric_limits<double>::infinity());
  const Eigen::Vector3d cam_pos = world_T_camera_.translation();
  for (int k = 0; k < n; ++k) {
    const double angle = yawOf(pose_) + k * model().angleIncrementRad();
    for (const std::string& type : config_.behavior.avoid_types) {
      const std::optional<double> r = trueRangeFrom(world_.scene, cam_pos, pose_.translation(),
                                                    angle, type, config_.scan.max_range_m);
      if (r && *r < out[static_cast<std::size_t>(k)]) out[static_cast<std::size_t>(k)] = *r;
    }
  }
}

void ClosedLoop::setCommand(double forward_mps, double turn_rad_s) {
  command_ = WanderCommand{};
  command_.forward_mps = forward_mps;
  command_.turn_rad_s = turn_rad_s;
  command_.backing_up = forward_mps < 0.0;
}

void ClosedLoop::moveMovers(double dt) {
  const RobotOptions& r = options_.robot;
  for (std::size_t i = 0; i < movers_.size(); ++i) {
    const Mover& m = world_.movers[i];
    MoverState& st = movers_[i];
    if (st.obstacle < 0) continue;
    Obstacle o = obstacles_[static_cast<std::size_t>(st.obstacle)];
    const Eigen::Vector2d target = m.waypoints[static_cast<std::size_t>(st.next)];
    const Eigen::Vector2d to = target - o.centre;
    const double dist = to.norm(), step = m.speed_mps * dt;
    const bool arrives = dist <= step;
    o.centre = arrives ? target : Eigen::Vector2d(o.centre + to * (step / dist));
    if (dist > 1e-9) o.yaw = std::atan2(to.y(), to.x());
    // Polite: it waits rather than come within 10 cm of the robot.
    const double now =
        clearance(obstacles_[static_cast<std::size_t>(st.obstacle)], pose_, r.length_m, r.width_m);
    const double next = clearance(o, pose_, r.length_m, r.width_m);
    // Within reach: was it seen shortly before it got there?
    constexpr double kReach = 0.3;
    if (!st.in_reach && now <= kReach) {
      st.seen_before_reach = t_ - st.last_seen_s <= config_.model.too_old_s;
    }
    st.in_reach = now <= kReach;
    if (next < kMoverGap && next < now) continue;
    if (arrives) st.next = (st.next + 1) % static_cast<int>(m.waypoints.size());
    obstacles_[static_cast<std::size_t>(st.obstacle)] = o;
    Box& b = world_.scene.boxes[static_cast<std::size_t>(m.box)];
    b.centre = o.centre;
    b.yaw = o.yaw;
  }
}

void ClosedLoop::markMoversSeen(const PlacedCamera& camera) {
  for (std::size_t i = 0; i < movers_.size(); ++i) {
    const Box& b = world_.scene.boxes[static_cast<std::size_t>(world_.movers[i].box)];
    const Eigen::Vector3d centre(b.centre.x(), b.centre.y(), b.z_min + 0.5 * b.size.z());
    const std::optional<Eigen::Vector2d> uv = camera.pointToPixel(centre);
    if (uv && uv->x() >= 0 && uv->y() >= 0 && uv->x() < camera.model().width() &&
        uv->y() < camera.model().height())
      movers_[i].last_seen_s = t_;
  }
}

void ClosedLoop::motionStep(double t) {
  const double dt = 1.0 / options_.motion_hz;
  moveMovers(dt);
  // The command of the last frame the sonar saw, slowed as its age asks
  // (the behaviour itself runs once per frame, in the sonar loop).
  const auto t0 = std::chrono::steady_clock::now();
  if (!options_.external_drive) command_ = sonar_->command(t);
  const auto t1 = std::chrono::steady_clock::now();
  model_us_ += std::chrono::duration<double, std::micro>(t1 - t0).count();
  const double v = command_.forward_mps, w = command_.turn_rad_s;
  // The step the legs try; against an obstacle, the body cannot move further
  // into what it touches but may move away from it: if the whole step is
  // refused, its translation alone, then its rotation alone (the body slides).
  // A step of the body: its translation along the heading halfway through the
  // turn (the midpoint rule), then the turn.
  auto step = [](const Eigen::Isometry2d& from, double ds, double dth) {
    return from * Eigen::Translation2d(ds * std::cos(0.5 * dth), ds * std::sin(0.5 * dth)) *
           Eigen::Rotation2Dd(dth);
  };
  auto stepped = [&](double vv, double ww) { return step(pose_, vv * dt, ww * dt); };
  const double now = clearanceAt(pose_);
  Eigen::Isometry2d next = pose_;
  bool moved = false;
  double c = now;
  for (const auto& [vv, ww] : {std::pair{v, w}, std::pair{v, 0.0}, std::pair{0.0, w}}) {
    const Eigen::Isometry2d candidate = stepped(vv, ww);
    const double cc = clearanceAt(candidate);
    if (cc > 0.0 || cc >= now) {
      next = candidate;
      c = cc;
      moved = true;
      break;
    }
  }
  if (!moved || c <= 0.0) {
    // Contact: counted once per touch, where the body was going.
    if (!in_contact_) {
      ++collisions_;
      if (first_collision_s_ < 0) first_collision_s_ = t;
      const Eigen::Isometry2d into = stepped(v, w);
      collision_points_.push_back(into.translation());
      // What it touched: a mover?
      int nearest = -1;
      double least = 1e9;
      for (std::size_t k = 0; k < obstacles_.size(); ++k) {
        const double d =
            clearance(obstacles_[k], into, options_.robot.length_m, options_.robot.width_m);
        if (d < least) {
          least = d;
          nearest = static_cast<int>(k);
        }
      }
      for (const MoverState& m : movers_) {
        if (m.obstacle != nearest) continue;
        ++collisions_moving_;
        if (!m.seen_before_reach) ++collisions_moving_unseen_;
      }
    }
    in_contact_ = true;
  } else {
    in_contact_ = false;
  }
  min_clearance_m_ = std::min(min_clearance_m_, moved ? c : now);
  // Odometry: what the legs report, with noise on each step's increments (a
  // blocked robot's legs still report the step: that is how walking robots err).
  std::normal_distribution<double> noise(0.0, options_.robot.odometry_noise);
  const double ds = v * dt * (1.0 + noise(rng_)), dth = w * dt * (1.0 + noise(rng_));
  odom_ = step(odom_, ds, dth);
  if (moved) {
    distance_m_ += (next.translation() - pose_.translation()).norm();
    pose_ = next;
    markCoverage();
  }
  path_.push_back(pose_);
  const auto t2 = std::chrono::steady_clock::now();
  addOdometry(t);
  model_us_ +=
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t2).count();
}

double ClosedLoop::coverage() const {
  int free = 0, visited = 0;
  for (std::size_t i = 0; i < free_cell_.size(); ++i) {
    free += free_cell_[i];
    visited += free_cell_[i] && visited_cell_[i];
  }
  return free > 0 ? static_cast<double>(visited) / free : 0.0;
}

RunMetrics ClosedLoop::metrics() const {
  RunMetrics m;
  m.seed = options_.seed;
  m.seconds = t_;
  m.collisions = collisions_;
  m.collisions_moving = collisions_moving_;
  m.collisions_moving_unseen = collisions_moving_unseen_;
  m.time_to_first_collision_s = first_collision_s_;
  m.coverage = coverage();
  m.distance_m = distance_m_;
  m.mean_speed_mps = t_ > 0 ? distance_m_ / t_ : 0.0;
  m.min_clearance_m = min_clearance_m_;
  std::vector<double> e = range_errors_;
  m.range_samples = static_cast<int>(e.size());
  if (!e.empty()) {
    std::sort(e.begin(), e.end());
    m.range_error_median_m = e[e.size() / 2];
    m.range_error_p95_m = e[std::min(e.size() - 1, static_cast<std::size_t>(0.95 * e.size()))];
  }
  m.frames = frames_;
  m.vision_us_per_frame = frames_ ? vision_us_ / frames_ : 0.0;
  m.model_us_per_frame = frames_ ? model_us_ / frames_ : 0.0;
  m.warnings = warnings_;
  m.frames_dropped = frames_dropped_;
  m.final_odometry_error_m = (odom_.translation() - pose_.translation()).norm();
  return m;
}

Result<ColorTable> trainOnWorld(const Config& config, const World& world,
                                const SimOptions& options) {
  Result<CameraIntrinsics> intrinsics = toIntrinsics(config.camera.camera_info);
  if (!intrinsics) return Error{intrinsics.error()};
  Result<CameraModel> cam = CameraModel::create(*intrinsics);
  if (!cam) return Error{cam.error()};
  std::vector<std::string> names;
  for (const ColorClass& k : config.colors.classes) names.push_back(k.name);
  ColorExamples examples(static_cast<int>(names.size()));
  Result<Eigen::Isometry3d> mount = poseFromXyzRpy(config.camera.pose.xyz, config.camera.pose.rpy);
  if (!mount) return Error{mount.error()};
  unsigned seed = 7;
  Renderer renderer(*cam);
  const FloorLighting lighting =
      FloorLighting::build(world.scene, options.render, moverBoxes(world));
  std::vector<std::uint8_t> rgb, labels;
  for (double yaw_deg = 0; yaw_deg < 360; yaw_deg += 45) {
    for (double tilt_deg : {0.0, 10.0}) {
      const Eigen::Isometry3d pose =
          worldTRobot(world.start * Eigen::Rotation2Dd(degToRad(yaw_deg))) *
          Eigen::Isometry3d(Eigen::AngleAxisd(degToRad(tilt_deg), Eigen::Vector3d::UnitY())) *
          *mount;
      Result<PlacedCamera> placed = PlacedCamera::create(*cam, pose);
      if (!placed) continue;
      RenderOptions ro = options.render;
      ro.seed = seed++;
      if (options.camera.auto_exposure || options.camera.auto_white_balance)  // exposed for it
        settledCamera(renderer, world.scene, *placed, ro, &lighting, options.camera).apply(ro);
      renderer.render(world.scene, *placed, ro, rgb, &labels, names, &lighting);
      if (Status s =
              internal::addRenderedExamples(examples, rgb, labels, cam->width(), cam->height());
          !s)
        return Error{s.error()};
    }
  }
  return internal::trainForConfig(examples, config);
}

namespace internal {

Status addRenderedExamples(ColorExamples& examples, const std::vector<std::uint8_t>& rgb,
                           const std::vector<std::uint8_t>& labels, int width, int height) {
  const std::vector<std::uint8_t> yuyv = rgbToYuyv(rgb, width, height);
  const ImageView view{yuyv.data(), width, height, 2 * width, PixelFormat::kYuyv};
  return examples.addLabelled(view, labels.data(), width);
}

Result<ColorTable> trainForConfig(const ColorExamples& examples, const Config& config) {
  return trainColorTable(examples, config.colors);
}

}  // namespace internal

}  // namespace vsonar::sim
