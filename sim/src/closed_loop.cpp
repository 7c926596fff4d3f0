#include "vsonar/sim/closed_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "vsonar/behavior.hpp"
#include "vsonar/training.hpp"

namespace vsonar::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kCell = 0.1;  // coverage cells (m)

Eigen::Vector2d rotate(const Eigen::Vector2d& v, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

// Signed distance from p to an oriented rectangle (centre, half sizes, yaw).
double boxDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& centre,
                   const Eigen::Vector2d& half, double yaw) {
  const Eigen::Vector2d q = rotate(p - centre, -yaw);
  const Eigen::Vector2d d(std::abs(q.x()) - half.x(), std::abs(q.y()) - half.y());
  const double outside = Eigen::Vector2d(std::max(d.x(), 0.0), std::max(d.y(), 0.0)).norm();
  return outside + std::min(std::max(d.x(), d.y()), 0.0);
}

// Points along the boundary of an oriented rectangle, every `step` metres.
void boundary(const Eigen::Vector2d& centre, const Eigen::Vector2d& half, double yaw, double step,
              std::vector<Eigen::Vector2d>& out) {
  out.clear();
  const Eigen::Vector2d corners[4] = {
      {half.x(), half.y()}, {-half.x(), half.y()}, {-half.x(), -half.y()}, {half.x(), -half.y()}};
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d a = corners[i], b = corners[(i + 1) % 4];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
    for (int k = 0; k < n; ++k) out.push_back(centre + rotate(a + (b - a) * (double(k) / n), yaw));
  }
}

bool insidePolygon(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    if ((poly[i].y() > p.y()) != (poly[j].y() > p.y()) &&
        p.x() < (poly[j].x() - poly[i].x()) * (p.y() - poly[i].y()) / (poly[j].y() - poly[i].y()) +
                    poly[i].x()) {
      in = !in;
    }
  }
  return in;
}

}  // namespace

Eigen::Isometry3d worldTRobot(const Eigen::Vector3d& pose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(Eigen::Vector3d(pose.x(), pose.y(), 0.0));
  T.rotate(Eigen::AngleAxisd(pose.z(), Eigen::Vector3d::UnitZ()));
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

double clearance(const Obstacle& o, const Eigen::Vector3d& pose, double length_m, double width_m) {
  const Eigen::Vector2d centre = pose.head<2>(), half(length_m / 2, width_m / 2);
  if (o.shape == Obstacle::Shape::kCircle) {
    return boxDistance(o.centre, centre, half, pose.z()) - o.radius;
  }
  // Two convex rectangles: the smallest signed distance of either's boundary
  // points to the other (sampled every 5 mm: exact to that for overlaps that
  // cross without a corner inside).
  thread_local std::vector<Eigen::Vector2d> pts;
  double d = 1e9;
  boundary(centre, half, pose.z(), 0.005, pts);
  for (const Eigen::Vector2d& p : pts) d = std::min(d, boxDistance(p, o.centre, o.half, o.yaw));
  boundary(o.centre, o.half, o.yaw, 0.005, pts);
  for (const Eigen::Vector2d& p : pts) d = std::min(d, boxDistance(p, centre, half, pose.z()));
  return d;
}

Result<std::unique_ptr<ClosedLoop>> ClosedLoop::create(const Config& config,
                                                       const ColorTable& table, const World& world,
                                                       const SimOptions& options) {
  if (!(options.seconds > 0) || !(options.vision_hz > 0) || !(options.motion_hz > 0)) {
    return Error{"sim: seconds, vision_hz and motion_hz must be > 0"};
  }
  Result<VisionPipeline> pipeline = VisionPipeline::create(config, table);
  if (!pipeline) return Error{pipeline.error()};
  std::unique_ptr<ClosedLoop> loop(
      new ClosedLoop(config, table, world, options, std::move(pipeline).value()));
  for (const Obstacle& o : loop->obstacles_) {
    if (clearance(o, world.start, options.robot.length_m, options.robot.width_m) <= 0.0) {
      return Error{"the robot's start (" + std::to_string(world.start.x()) + ", " +
                   std::to_string(world.start.y()) + ") overlaps a " + o.type};
    }
  }
  return loop;
}

ClosedLoop::ClosedLoop(const Config& config, const ColorTable&, const World& world,
                       const SimOptions& options, VisionPipeline pipeline)
    : config_(config),
      world_(world),
      options_(options),
      pipeline_(std::make_unique<VisionPipeline>(std::move(pipeline))),
      model_(config.model, static_cast<int>(std::lround(2 * kPi / config.scan.angleIncrementRad())),
             pipeline_->objects().numTypes()),
      tracker_(config.model),
      obstacles_(obstaclesOf(world.scene, config.behavior.avoid_types, options.robot.height_m)),
      rng_(options.seed),
      pose_(world.start),
      odom_(world.start) {
  avoid_mask_ = avoidTypeMask(config);
  if (world_.free_area.empty()) world_.free_area = world_.scene.floor_extent;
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
        bool free = insidePolygon(world_.free_area, c);
        for (const Obstacle& o : obstacles_) {
          const double d = o.shape == Obstacle::Shape::kCircle
                               ? (c - o.centre).norm() - o.radius
                               : boxDistance(c, o.centre, o.half, o.yaw);
          free = free && d > 0.0;
        }
        free_cell_[static_cast<std::size_t>(j) * grid_w_ + i] = free;
      }
    }
  }
  Eigen::Isometry2d unused;
  tracker_.update(0.0, odom_.x(), odom_.y(), odom_.z(), unused);
  path_.push_back(pose_);
  min_clearance_m_ = clearanceAt(pose_);
  markCoverage();
}

Eigen::Isometry3d ClosedLoop::robotTCamera(double t) const {
  const RobotOptions& r = options_.robot;
  const double pan = r.head_pan_period_s > 0 ? r.head_pan_amplitude_deg * kPi / 180 *
                                                   std::sin(2 * kPi * t / r.head_pan_period_s)
                                             : 0.0;
  return Eigen::Isometry3d(Eigen::AngleAxisd(pan, Eigen::Vector3d::UnitZ())) *
         pipeline_->configuredPose();
}

double ClosedLoop::clearanceAt(const Eigen::Vector3d& pose) const {
  double d = 1e9;
  for (const Obstacle& o : obstacles_) {
    d = std::min(d, clearance(o, pose, options_.robot.length_m, options_.robot.width_m));
  }
  return d;
}

void ClosedLoop::markCoverage() {
  if (grid_w_ == 0) return;
  const double hl = options_.robot.length_m / 2, hw = options_.robot.width_m / 2;
  const Eigen::Vector2d centre = pose_.head<2>();
  const double reach = std::hypot(hl, hw);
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
      if (boxDistance(c, centre, {hl, hw}, pose_.z()) <= 0.0)
        visited_cell_[static_cast<std::size_t>(j) * grid_w_ + i] = 1;
    }
  }
}

bool ClosedLoop::step() {
  const double tv = next_frame_ / options_.vision_hz, tm = next_motion_ / options_.motion_hz;
  const double t = std::min(tv, tm);
  if (t > options_.seconds) return false;
  t_ = t;
  if (tv <= tm) {
    visionStep(tv);
    ++next_frame_;
  } else {
    motionStep(tm);
    ++next_motion_;
  }
  return true;
}

void ClosedLoop::visionStep(double t) {
  const Eigen::Isometry3d robot_T_camera = robotTCamera(t);
  const CameraModel& cam = pipeline_->camera();
  Result<PlacedCamera> placed = PlacedCamera::create(cam, worldTRobot(pose_) * robot_T_camera);
  if (!placed) return;
  RenderOptions ro;
  ro.seed = options_.seed * 100003u + static_cast<unsigned>(next_frame_);
  renderRgb(world_.scene, *placed, ro, rgb_);
  yuyv_ = rgbToYuyv(rgb_, cam.width(), cam.height());
  const ImageView view{yuyv_.data(), cam.width(), cam.height(), 2 * cam.width(),
                       PixelFormat::kYuyv};
  const auto t0 = std::chrono::steady_clock::now();
  const Status s = pipeline_->process(view, robot_T_camera, vision_);
  const auto t1 = std::chrono::steady_clock::now();
  if (!s) return;
  (void)model_.visionUpdate(vision_, t);
  const auto t2 = std::chrono::steady_clock::now();
  vision_us_ += std::chrono::duration<double, std::micro>(t1 - t0).count();
  model_us_ += std::chrono::duration<double, std::micro>(t2 - t1).count();
  ++frames_;
  // Range error against the truth, for the detections of avoided types.
  if (options_.truth_every_n_frames > 0 && next_frame_ % options_.truth_every_n_frames == 0) {
    const Eigen::Vector3d cam_pos = placed->position();
    for (int k = 0; k < vision_.numRays(); ++k) {
      const RayResult& ray = vision_.ray(k);
      if (!ray.in_view) continue;
      for (int i = 0; i < vision_.numTypes(); ++i) {
        const Detection& d = vision_.at(k, i);
        if (!d.valid || !((avoid_mask_ >> i) & 1u) || !std::isfinite(d.range_m)) continue;
        const std::optional<double> truth =
            trueRangeFrom(world_.scene, cam_pos, pose_.head<2>(), pose_.z() + ray.angle_rad,
                          pipeline_->objects().typeName(i), d.range_m + 0.5);
        if (truth) range_errors_.push_back(std::abs(d.range_m - *truth));
      }
    }
  }
}

void ClosedLoop::motionStep(double t) {
  const double dt = 1.0 / options_.motion_hz;
  // The behaviour's command from what the robot knows.
  model_.nearestRanges(avoid_mask_, ranges_);
  command_ = wander(ranges_, config_.behavior);
  const double v = command_.forward_mps, w = command_.turn_rad_s;
  Eigen::Vector3d next = pose_;
  next.z() += w * dt;
  const double mid = pose_.z() + 0.5 * w * dt;
  next.x() += v * dt * std::cos(mid);
  next.y() += v * dt * std::sin(mid);
  const double c = clearanceAt(next);
  bool moved = true;
  // Touching: the body cannot move further into what it touches, but may move
  // away from it (backing up, turning free).
  if (c <= 0.0 && c < clearanceAt(pose_)) {
    // Contact: the body stops against the obstacle (the step is not taken).
    if (!in_contact_) {
      ++collisions_;
      if (first_collision_s_ < 0) first_collision_s_ = t;
      collision_points_.push_back(next.head<2>());
    }
    in_contact_ = true;
    moved = false;
  } else {
    in_contact_ = c <= 0.0;
    min_clearance_m_ = std::min(min_clearance_m_, c);
  }
  // Odometry: what the legs report, with noise on each step's increments (a
  // blocked robot's legs still report the step: that is how walking robots err).
  std::normal_distribution<double> noise(0.0, options_.robot.odometry_noise);
  const double ds = v * dt * (1.0 + noise(rng_)), dth = w * dt * (1.0 + noise(rng_));
  const double omid = odom_.z() + 0.5 * dth;
  odom_ += Eigen::Vector3d(ds * std::cos(omid), ds * std::sin(omid), dth);
  if (moved) {
    distance_m_ += (next.head<2>() - pose_.head<2>()).norm();
    pose_ = next;
    markCoverage();
  }
  path_.push_back(pose_);
  Eigen::Isometry2d new_T_old;
  if (tracker_.update(t, odom_.x(), odom_.y(), odom_.z(), new_T_old) == OdometryEvent::kMoved) {
    model_.motionUpdate(new_T_old, t);
  }
}

RunMetrics ClosedLoop::metrics() const {
  RunMetrics m;
  m.seed = options_.seed;
  m.seconds = t_;
  m.collisions = collisions_;
  m.time_to_first_collision_s = first_collision_s_;
  int free = 0, visited = 0;
  for (std::size_t i = 0; i < free_cell_.size(); ++i) {
    free += free_cell_[i];
    visited += free_cell_[i] && visited_cell_[i];
  }
  m.coverage = free > 0 ? static_cast<double>(visited) / free : 0.0;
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
  m.final_odometry_error_m = (odom_.head<2>() - pose_.head<2>()).norm();
  return m;
}

Result<ColorTable> trainOnWorld(const Config& config, const World& world) {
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
  std::vector<std::uint8_t> rgb, labels;
  for (double yaw_deg = 0; yaw_deg < 360; yaw_deg += 45) {
    for (double tilt_deg : {0.0, 10.0}) {
      const Eigen::Isometry3d pose =
          worldTRobot(world.start + Eigen::Vector3d(0, 0, yaw_deg * kPi / 180)) *
          Eigen::Isometry3d(Eigen::AngleAxisd(tilt_deg * kPi / 180, Eigen::Vector3d::UnitY())) *
          *mount;
      Result<PlacedCamera> placed = PlacedCamera::create(*cam, pose);
      if (!placed) continue;
      RenderOptions ro;
      ro.seed = seed++;
      renderRgb(world.scene, *placed, ro, rgb, &labels, names);
      const std::vector<std::uint8_t> yuyv = rgbToYuyv(rgb, cam->width(), cam->height());
      const ImageView view{yuyv.data(), cam->width(), cam->height(), 2 * cam->width(),
                           PixelFormat::kYuyv};
      if (Status s = examples.addLabelled(view, labels.data(), cam->width()); !s)
        return Error{s.error()};
    }
  }
  std::vector<ClassTraining> params;
  for (const ColorClass& k : config.colors.classes) params.push_back({k.confidence});
  return trainColorTable(examples, params, unknownClassId(config.colors), config.colors.training);
}

}  // namespace vsonar::sim
