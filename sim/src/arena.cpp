#include "vsonar/sim/arena.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "vsonar/angles.hpp"

namespace vsonar::sim {
namespace {

constexpr double kLength = 4.2, kWidth = 2.7, kWall = 0.1, kWallHeight = 0.12;

Surface surf(Eigen::Vector3d rgb, const char* color_class, const char* type) {
  return Surface{std::move(rgb), color_class, type};
}

}  // namespace

namespace {

double segmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

Scene buildArena(const ArenaOptions& o, std::vector<Mover>* movers) {
  // Arena → robot frame.
  const double c = std::cos(o.robot_yaw), s = std::sin(o.robot_yaw);
  auto toRobot = [&](double x, double y) {
    const double dx = x - o.robot_x, dy = y - o.robot_y;
    return Eigen::Vector2d(c * dx + s * dy, -s * dx + c * dy);
  };
  Scene scene;
  const double hl = kLength / 2, hw = kWidth / 2;
  scene.floor_extent = {toRobot(-hl - kWall, -hw - kWall), toRobot(hl + kWall, -hw - kWall),
                        toRobot(hl + kWall, hw + kWall), toRobot(-hl - kWall, hw + kWall)};
  scene.outside = surf({105, 98, 92}, "unknown", "unknown_obstacle");
  auto box = [&](double x, double y, double lx, double ly, double h, double yaw, Surface sf) {
    Box b;
    b.centre = toRobot(x, y);
    b.size = {lx, ly, h};
    b.yaw = yaw - o.robot_yaw;
    b.surface = std::move(sf);
    scene.boxes.push_back(b);
  };
  const Surface white = surf({238, 238, 232}, "white", "wall");
  box(0, hw + kWall / 2, kLength + 2 * kWall, kWall, kWallHeight, 0, white);
  box(0, -hw - kWall / 2, kLength + 2 * kWall, kWall, kWallHeight, 0, white);
  for (double side : {-1.0, 1.0}) {  // short walls with a goal in the middle
    box(side * (hl + kWall / 2), 0.85, kWall, 1.0, kWallHeight, 0, white);
    box(side * (hl + kWall / 2), -0.85, kWall, 1.0, kWallHeight, 0, white);
    box(side * (hl + 0.2), 0, 0.2, 0.7, 0.3, 0,
        side > 0 ? surf({52, 186, 208}, "cyan", "cyan_goal")
                 : surf({232, 206, 44}, "yellow", "yellow_goal"));
  }
  FloorRegion stripe;  // the centre line, 25 mm wide
  stripe.polygon = {toRobot(-0.0125, -hw), toRobot(0.0125, -hw), toRobot(0.0125, hw),
                    toRobot(-0.0125, hw)};
  stripe.surface = surf({236, 236, 236}, "white", "stripe");
  scene.regions.push_back(stripe);

  if (!o.clutter) return scene;
  std::mt19937 rng(o.clutter_seed);
  std::uniform_real_distribution<double> ux(-hl + 0.3, hl - 0.3), uy(-hw + 0.3, hw - 0.3),
      uyaw(0, kPi);
  std::uniform_real_distribution<double> ur(o.in_view_min_m, o.in_view_max_m),
      ua(-o.in_view_half_angle_rad, o.in_view_half_angle_rad);
  std::vector<Eigen::Vector2d> placed;
  auto freeSpot = [&](Eigen::Vector2d& p) {
    for (int tries = 0; tries < 200; ++tries) {
      if (o.in_view) {
        const double r = ur(rng), a = ua(rng) + o.robot_yaw;
        p = {o.robot_x + r * std::cos(a), o.robot_y + r * std::sin(a)};
        if (std::abs(p.x()) > hl - 0.2 || std::abs(p.y()) > hw - 0.2) continue;
      } else {
        p = {ux(rng), uy(rng)};
      }
      bool clear = std::hypot(p.x() - o.robot_x, p.y() - o.robot_y) > 0.45;
      for (const Eigen::Vector3d& k : o.keep_clear)
        clear = clear && std::hypot(p.x() - k.x(), p.y() - k.y()) > k.z();
      for (const Eigen::Vector2d& q : placed) clear = clear && (p - q).norm() > 0.35;
      if (clear) break;
    }
    placed.push_back(p);
  };
  Eigen::Vector2d p;
  if (o.robots_and_ball) {
    freeSpot(p);
    box(p.x(), p.y(), 0.28, 0.16, 0.22, uyaw(rng), surf({200, 30, 40}, "red", "red_robot"));
    freeSpot(p);
    box(p.x(), p.y(), 0.28, 0.16, 0.22, uyaw(rng), surf({40, 60, 180}, "blue", "blue_robot"));
    freeSpot(p);
    Sphere ball;
    ball.centre = {toRobot(p.x(), p.y()).x(), toRobot(p.x(), p.y()).y(), 0.04};
    ball.radius = 0.04;
    ball.surface = surf({250, 120, 30}, "orange", "ball");
    scene.spheres.push_back(ball);
  }
  // Robots walking to and fro on a straight line clear of everything placed.
  for (int i = 0; movers != nullptr && i < o.moving_robots; ++i) {
    std::uniform_real_distribution<double> mx(-hl + 0.35, hl - 0.35), my(-hw + 0.35, hw - 0.35);
    Eigen::Vector2d a, b;
    bool found = false;
    for (int tries = 0; tries < 500 && !found; ++tries) {
      a = {mx(rng), my(rng)};
      b = {mx(rng), my(rng)};
      if ((b - a).norm() < 0.8) continue;
      found = segmentDistance({o.robot_x, o.robot_y}, a, b) > 0.7;
      for (const Eigen::Vector3d& k : o.keep_clear)
        found = found && segmentDistance(k.head<2>(), a, b) > k.z();
      for (const Eigen::Vector2d& q : placed) found = found && segmentDistance(q, a, b) > 0.45;
    }
    if (!found) break;
    for (int k = 0; k <= 10; ++k) placed.push_back(a + (b - a) * (k / 10.0));
    Mover m;
    m.box = static_cast<int>(scene.boxes.size());
    m.waypoints = {toRobot(a.x(), a.y()), toRobot(b.x(), b.y())};
    m.speed_mps = 0.1;
    box(a.x(), a.y(), 0.28, 0.16, 0.22, 0,
        i % 2 == 0 ? surf({200, 30, 40}, "red", "red_robot")
                   : surf({40, 60, 180}, "blue", "blue_robot"));
    movers->push_back(m);
  }
  const Eigen::Vector3d unknown_colours[] = {
      {120, 82, 52}, {110, 60, 140}, {60, 60, 66}, {150, 120, 100}};
  for (int i = 0; i < o.obstacles; ++i) {
    freeSpot(p);
    const Surface sf = surf(unknown_colours[i % 4], "unknown", "unknown_obstacle");
    if (i % 2 == 0) {
      std::uniform_real_distribution<double> size(0.08, 0.3);
      box(p.x(), p.y(), size(rng), size(rng), 0.05 + size(rng), uyaw(rng), sf);
    } else {
      Cylinder cy;
      cy.centre = toRobot(p.x(), p.y());
      cy.radius = 0.03 + 0.05 * (rng() % 100) / 100.0;
      cy.height = 0.1 + 0.3 * (rng() % 100) / 100.0;
      cy.surface = sf;
      scene.cylinders.push_back(cy);
    }
  }
  return scene;
}

}  // namespace

Scene paperArena(const ArenaOptions& options) { return buildArena(options, nullptr); }

World paperWorld(const ArenaOptions& options) {
  World w;
  w.scene = buildArena(options, &w.movers);
  // The arena in the robot's frame: the start is its origin.
  w.start = Eigen::Isometry2d::Identity();
  const double hl = kLength / 2, hw = kWidth / 2;
  const double c = std::cos(options.robot_yaw), s = std::sin(options.robot_yaw);
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(-hl, -hw), Eigen::Vector2d(hl, -hw),
                                   Eigen::Vector2d(hl, hw), Eigen::Vector2d(-hl, hw)}) {
    const double dx = p.x() - options.robot_x, dy = p.y() - options.robot_y;
    w.free_area.emplace_back(c * dx + s * dy, -s * dx + c * dy);
  }
  return w;
}

World defaultWorld(unsigned seed, int obstacles, int moving_robots) {
  ArenaOptions a;
  a.robot_x = 0.0;
  a.robot_y = 0.0;
  a.robot_yaw = 0.0;
  a.clutter_seed = seed;
  a.obstacles = obstacles;
  a.moving_robots = moving_robots;
  return paperWorld(a);
}

}  // namespace vsonar::sim
