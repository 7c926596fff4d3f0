#include "vsonar/sim/arena.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "vsonar/angles.hpp"
#include "vsonar/sim/hard_scene.hpp"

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

// The scene being built, and the arena's coordinates (origin at its centre, x
// along its length) turned into the robot's frame.
class ArenaScene {
 public:
  explicit ArenaScene(const ArenaOptions& o)
      : o_(o), c_(std::cos(o.robot_yaw)), s_(std::sin(o.robot_yaw)) {}

  Eigen::Vector2d toRobot(double x, double y) const {
    const double dx = x - o_.robot_x, dy = y - o_.robot_y;
    return Eigen::Vector2d(c_ * dx + s_ * dy, -s_ * dx + c_ * dy);
  }
  // A box at arena (x, y) of size lx x ly x h, turned by yaw in the arena.
  void box(double x, double y, double lx, double ly, double h, double yaw, Surface sf) {
    Box b;
    b.centre = toRobot(x, y);
    b.size = {lx, ly, h};
    b.yaw = yaw - o_.robot_yaw;
    b.surface = std::move(sf);
    scene.boxes.push_back(b);
  }

  Scene scene;

 private:
  const ArenaOptions& o_;
  double c_, s_;
};

// The floor, the walls with a goal in each short one, and the centre stripe.
void addWallsAndGoals(ArenaScene& a) {
  Scene& scene = a.scene;
  const double hl = kLength / 2, hw = kWidth / 2;
  scene.floor_extent = {a.toRobot(-hl - kWall, -hw - kWall), a.toRobot(hl + kWall, -hw - kWall),
                        a.toRobot(hl + kWall, hw + kWall), a.toRobot(-hl - kWall, hw + kWall)};
  scene.outside = surf({105, 98, 92}, "unknown", "unknown_obstacle");
  const Surface white = surf({238, 238, 232}, "white", "wall");
  a.box(0, hw + kWall / 2, kLength + 2 * kWall, kWall, kWallHeight, 0, white);
  a.box(0, -hw - kWall / 2, kLength + 2 * kWall, kWall, kWallHeight, 0, white);
  for (double side : {-1.0, 1.0}) {  // short walls with a goal in the middle
    a.box(side * (hl + kWall / 2), 0.85, kWall, 1.0, kWallHeight, 0, white);
    a.box(side * (hl + kWall / 2), -0.85, kWall, 1.0, kWallHeight, 0, white);
    a.box(side * (hl + 0.2), 0, 0.2, 0.7, 0.3, 0,
          side > 0 ? surf({52, 186, 208}, "cyan", "cyan_goal")
                   : surf({232, 206, 44}, "yellow", "yellow_goal"));
  }
  FloorRegion stripe;  // the centre line, 25 mm wide
  stripe.polygon = {a.toRobot(-0.0125, -hw), a.toRobot(0.0125, -hw), a.toRobot(0.0125, hw),
                    a.toRobot(-0.0125, hw)};
  stripe.surface = surf({236, 236, 236}, "white", "stripe");
  scene.regions.push_back(stripe);
}

// The random clutter's generator and the spots taken so far. Every draw comes
// from the one generator, in the order the objects are placed, so a seed
// gives one arena.
class Clutter {
 public:
  explicit Clutter(const ArenaOptions& o)
      : rng(o.clutter_seed),
        o_(o),
        ux_(-kLength / 2 + 0.3, kLength / 2 - 0.3),
        uy_(-kWidth / 2 + 0.3, kWidth / 2 - 0.3),
        ur_(o.in_view_min_m, o.in_view_max_m),
        ua_(-o.in_view_half_angle_rad, o.in_view_half_angle_rad) {}

  // Takes a spot clear of the robot, the keep-clear circles and the spots
  // taken so far (after 200 tries, the last one tried).
  void freeSpot(Eigen::Vector2d& p) {
    const double hl = kLength / 2, hw = kWidth / 2;
    for (int tries = 0; tries < 200; ++tries) {
      if (o_.in_view) {
        const double r = ur_(rng), a = ua_(rng) + o_.robot_yaw;
        p = {o_.robot_x + r * std::cos(a), o_.robot_y + r * std::sin(a)};
        if (std::abs(p.x()) > hl - 0.2 || std::abs(p.y()) > hw - 0.2) continue;
      } else {
        p = {ux_(rng), uy_(rng)};
      }
      bool clear = std::hypot(p.x() - o_.robot_x, p.y() - o_.robot_y) > 0.45;
      for (const Eigen::Vector3d& k : o_.keep_clear)
        clear = clear && std::hypot(p.x() - k.x(), p.y() - k.y()) > k.z();
      for (const Eigen::Vector2d& q : placed) clear = clear && (p - q).norm() > 0.35;
      if (clear) break;
    }
    placed.push_back(p);
  }

  std::mt19937 rng;
  std::uniform_real_distribution<double> uyaw{0, kPi};
  std::vector<Eigen::Vector2d> placed;

 private:
  const ArenaOptions& o_;
  std::uniform_real_distribution<double> ux_, uy_, ur_, ua_;
};

// The red and the blue robot standing, and the ball.
void addRobotsAndBall(ArenaScene& a, Clutter& clutter) {
  std::mt19937& rng = clutter.rng;
  Eigen::Vector2d p;
  clutter.freeSpot(p);
  a.box(p.x(), p.y(), 0.28, 0.16, 0.22, clutter.uyaw(rng), surf({200, 30, 40}, "red", "red_robot"));
  clutter.freeSpot(p);
  a.box(p.x(), p.y(), 0.28, 0.16, 0.22, clutter.uyaw(rng),
        surf({40, 60, 180}, "blue", "blue_robot"));
  clutter.freeSpot(p);
  Sphere ball;
  ball.centre = {a.toRobot(p.x(), p.y()).x(), a.toRobot(p.x(), p.y()).y(), 0.04};
  ball.radius = 0.04;
  ball.surface = surf({250, 120, 30}, "orange", "ball");
  a.scene.spheres.push_back(ball);
}

// Robots walking to and fro on a straight line clear of everything placed,
// red and blue in turn, as many as find a line.
void addMovers(ArenaScene& a, Clutter& clutter, const ArenaOptions& o, std::vector<Mover>& movers) {
  const double hl = kLength / 2, hw = kWidth / 2;
  std::mt19937& rng = clutter.rng;
  for (int i = 0; i < o.moving_robots; ++i) {
    std::uniform_real_distribution<double> mx(-hl + 0.35, hl - 0.35), my(-hw + 0.35, hw - 0.35);
    Eigen::Vector2d p, q;
    bool found = false;
    for (int tries = 0; tries < 500 && !found; ++tries) {
      p = {mx(rng), my(rng)};
      q = {mx(rng), my(rng)};
      if ((q - p).norm() < 0.8) continue;
      found = segmentDistance({o.robot_x, o.robot_y}, p, q) > 0.7;
      for (const Eigen::Vector3d& k : o.keep_clear)
        found = found && segmentDistance(k.head<2>(), p, q) > k.z();
      for (const Eigen::Vector2d& r : clutter.placed)
        found = found && segmentDistance(r, p, q) > 0.45;
    }
    if (!found) break;
    for (int k = 0; k <= 10; ++k) clutter.placed.push_back(p + (q - p) * (k / 10.0));
    Mover m;
    m.box = static_cast<int>(a.scene.boxes.size());
    m.waypoints = {a.toRobot(p.x(), p.y()), a.toRobot(q.x(), q.y())};
    m.speed_mps = 0.1;
    a.box(p.x(), p.y(), 0.28, 0.16, 0.22, 0,
          i % 2 == 0 ? surf({200, 30, 40}, "red", "red_robot")
                     : surf({40, 60, 180}, "blue", "blue_robot"));
    movers.push_back(m);
  }
}

// The unknown obstacles: boxes and cylinders in turn, of four colours.
void addObstacles(ArenaScene& a, Clutter& clutter, int obstacles) {
  std::mt19937& rng = clutter.rng;
  const Eigen::Vector3d unknown_colours[] = {
      {120, 82, 52}, {110, 60, 140}, {60, 60, 66}, {150, 120, 100}};
  Eigen::Vector2d p;
  for (int i = 0; i < obstacles; ++i) {
    clutter.freeSpot(p);
    const Surface sf = surf(unknown_colours[i % 4], "unknown", "unknown_obstacle");
    if (i % 2 == 0) {
      // The draws named, in the order GCC made them as arguments (right to
      // left; C++ leaves it open), so that every compiler builds these worlds.
      std::uniform_real_distribution<double> size(0.08, 0.3);
      const double yaw = clutter.uyaw(rng), height = 0.05 + size(rng);
      const double width = size(rng), length = size(rng);
      a.box(p.x(), p.y(), length, width, height, yaw, sf);
    } else {
      Cylinder cy;
      cy.centre = a.toRobot(p.x(), p.y());
      cy.radius = 0.03 + 0.05 * (rng() % 100) / 100.0;
      cy.height = 0.1 + 0.3 * (rng() % 100) / 100.0;
      cy.surface = sf;
      a.scene.cylinders.push_back(cy);
    }
  }
}

// Mats under everything flat the arena has (the centre stripe is painted over
// them), from their own generator.
void addMats(ArenaScene& a, const ArenaOptions& o) {
  std::mt19937 rng(o.clutter_seed * 0x9E3779B1u + 0x6D617473u);  // "mats"
  std::uniform_real_distribution<double> length(0.5, 1.6), width(0.4, 1.2), yaw(0, kPi),
      shade(0.85, 1.15), unit(0, 1);
  std::vector<FloorRegion> mats;
  for (int i = 0; i < o.mats; ++i) {
    const double l = length(rng), w = width(rng), r = 0.5 * std::hypot(l, w);
    const double hx = std::max(0.0, kLength / 2 - r), hy = std::max(0.0, kWidth / 2 - r);
    const double x = (2 * unit(rng) - 1) * hx, y = (2 * unit(rng) - 1) * hy;
    const double turn = yaw(rng);
    // Named draws, in this order on every compiler (an expression's operands
    // are not sequenced).
    const double k = shade(rng);
    const std::size_t colour = rng() % matColours().size();
    const Eigen::Vector3d rgb = matColours()[colour] * k;
    FloorRegion m;
    for (const Eigen::Vector2d& p : rectangle({x, y}, l, w, turn))
      m.polygon.push_back(a.toRobot(p.x(), p.y()));
    m.surface = surf(rgb.cwiseMin(255.0), a.scene.floor.color_class.c_str(), "");  // floor
    mats.push_back(std::move(m));
  }
  a.scene.regions.insert(a.scene.regions.begin(), mats.begin(), mats.end());
}

Scene buildArena(const ArenaOptions& o, std::vector<Mover>* movers) {
  ArenaScene a(o);
  addWallsAndGoals(a);
  if (!o.clutter) return a.scene;
  addMats(a, o);
  Clutter clutter(o);
  if (o.robots_and_ball) addRobotsAndBall(a, clutter);
  if (movers != nullptr) addMovers(a, clutter, o, *movers);
  addObstacles(a, clutter, o.obstacles);
  return a.scene;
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

World defaultWorld(unsigned seed, int obstacles, int moving_robots, int mats) {
  ArenaOptions a;
  a.robot_x = 0.0;
  a.robot_y = 0.0;
  a.robot_yaw = 0.0;
  a.clutter_seed = seed;
  a.obstacles = obstacles;
  a.moving_robots = moving_robots;
  a.mats = mats;
  return paperWorld(a);
}

}  // namespace vsonar::sim
