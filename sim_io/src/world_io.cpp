#include "vsonar/sim_io/world_io.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <sstream>

#include "vsonar/angles.hpp"
#include "vsonar/io/file_util.hpp"
#include "vsonar/sim/arena.hpp"
#include "vsonar/sim/render.hpp"
#include "yaml_util.hpp"

namespace vsonar::io {
namespace {

// A world file's limits (docs/worlds.md): every number within +-1e5 (lengths,
// colours, temperatures alike), every count at most 10,000, the floor within a
// 200 m square and at most 2,000 solid objects, so that no file makes the
// simulator's set-up or its coverage grid unbounded.
constexpr double kMaxWorldNumber = 1e5;
constexpr int kMaxWorldCount = 10000;
constexpr double kMaxFloorSpanM = 200.0;
constexpr std::size_t kMaxSolids = 2000;

using internal::describe;
using internal::fail;
using internal::checkKeys;
using internal::scalarAs;
using internal::YamlError;

bool absent(const YAML::Node& n) { return !n || n.IsNull(); }

// One mapping of the file: its keys read once each, the rest rejected by done().
class Map {
 public:
  Map(const YAML::Node& node, std::string path) : node_(node), path_(std::move(path)) {
    if (!node_.IsMap()) fail(path_, "expected a mapping, got " + describe(node_));
  }
  const std::string& path() const { return path_; }
  std::string child(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  YAML::Node take(const std::string& key) {
    known_.insert(key);
    return node_[key];
  }
  bool has(const std::string& key) const { return node_[key] && !node_[key].IsNull(); }
  // An optional mapping under key: none when the key is absent or null.
  std::optional<Map> section(const std::string& key) {
    const bool present = has(key);
    const YAML::Node n = take(key);
    if (!present) return std::nullopt;
    return Map(n, child(key));
  }

  double number(const std::string& key, double fallback) {
    const YAML::Node n = take(key);
    if (absent(n)) return fallback;
    const double v = scalarAs<double>(n, child(key), "a number");
    if (!(std::abs(v) <= kMaxWorldNumber))
      fail(child(key), "expected a finite number within +-" + fmt(kMaxWorldNumber));
    return v;
  }
  // A size: > 0 (a shape of size 0 is degenerate).
  double positive(const std::string& key, double fallback) {
    const double v = number(key, fallback);
    if (!(v > 0.0)) fail(child(key), "must be > 0 (a degenerate shape), got " + fmt(v));
    return v;
  }
  int count(const std::string& key, int fallback) {
    const YAML::Node n = take(key);
    if (absent(n)) return fallback;
    const int v = scalarAs<int>(n, child(key), "an integer");
    if (v < 0 || v > kMaxWorldCount)
      fail(child(key), "must lie in 0.." + std::to_string(kMaxWorldCount));
    return v;
  }
  bool flag(const std::string& key, bool fallback) {
    const YAML::Node n = take(key);
    return !absent(n) ? scalarAs<bool>(n, child(key), "true or false") : fallback;
  }
  std::string text(const std::string& key, const std::string& fallback) {
    const YAML::Node n = take(key);
    return !absent(n) ? scalarAs<std::string>(n, child(key), "a string") : fallback;
  }
  std::vector<double> numbers(const std::string& key, std::size_t size, bool required) {
    const YAML::Node n = take(key);
    if (absent(n)) {
      if (required) fail(child(key), "missing (" + std::to_string(size) + " numbers)");
      return {};
    }
    if (!n.IsSequence() || n.size() != size)
      fail(child(key), "expected " + std::to_string(size) + " numbers, got " + describe(n));
    std::vector<double> out;
    for (std::size_t i = 0; i < size; ++i) {
      out.push_back(scalarAs<double>(n[i], child(key) + "[" + std::to_string(i) + "]", "a number"));
      if (!(std::abs(out.back()) <= kMaxWorldNumber))
        fail(child(key), "expected finite numbers within +-" + fmt(kMaxWorldNumber));
    }
    return out;
  }
  Eigen::Vector2d xy(const std::string& key) {
    const std::vector<double> v = numbers(key, 2, true);
    return {v[0], v[1]};
  }
  Eigen::Vector3d rgb(const std::string& key, const Eigen::Vector3d& fallback) {
    const std::vector<double> v = numbers(key, 3, false);
    if (v.empty()) return fallback;
    for (double c : v)
      if (c < 0 || c > 255) fail(child(key), "expected 3 numbers 0..255 (r, g, b)");
    return {v[0], v[1], v[2]};
  }
  std::vector<Eigen::Vector2d> points(const std::string& key, std::size_t min_points) {
    const YAML::Node n = take(key);
    if (absent(n)) fail(child(key), "missing (a list of [x, y])");
    if (!n.IsSequence()) fail(child(key), "expected a list of [x, y], got " + describe(n));
    std::vector<Eigen::Vector2d> out;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string p = child(key) + "[" + std::to_string(i) + "]";
      if (!n[i].IsSequence() || n[i].size() != 2) fail(p, "expected [x, y], got " + describe(n[i]));
      out.emplace_back(scalarAs<double>(n[i][0], p, "a number"),
                       scalarAs<double>(n[i][1], p, "a number"));
      if (!(out.back().cwiseAbs().maxCoeff() <= kMaxWorldNumber))
        fail(p, "expected finite numbers within +-" + fmt(kMaxWorldNumber));
    }
    if (out.size() < min_points)
      fail(child(key), "needs at least " + std::to_string(min_points) + " points, got " +
                           std::to_string(out.size()));
    return out;
  }
  void done() const { checkKeys(node_, path_, known_); }

  static std::string fmt(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }

 private:
  YAML::Node node_;
  std::string path_;
  std::set<std::string> known_;
};

// Each entry of a list under `key`, as a Map named key[i].
template <class F>
void eachOf(Map& parent, const std::string& key, F&& f) {
  const YAML::Node n = parent.take(key);
  if (absent(n)) return;
  if (!n.IsSequence()) fail(parent.child(key), "expected a list, got " + describe(n));
  for (std::size_t i = 0; i < n.size(); ++i) {
    Map m(n[i], parent.child(key) + "[" + std::to_string(i) + "]");
    f(m);
    m.done();
  }
}

sim::Surface surfaceOf(Map& m, const Eigen::Vector3d& rgb, const std::string& color_class,
                       const std::string& type) {
  sim::Surface s;
  s.rgb = m.rgb("rgb", rgb);
  s.color_class = m.text("class", color_class);
  s.object_type = m.text("type", type);
  if (m.has("kind")) {
    const std::string kind = m.text("kind", "");
    const std::optional<TruthKind> k = parseTruthKind(kind);
    if (!k)
      fail(m.child("kind"),
           "expected wall, obstacle, robot, ball, tape or line, got '" + kind + "'");
    s.kind = *k;
  } else {
    m.take("kind");
  }
  return s;
}

// `lighting: {ambient, brightness, lights: [{x, y, z, radius, intensity, temperature_k}]}`.
void readLighting(Map& top, sim::Scene& scene) {
  std::optional<Map> section = top.section("lighting");
  if (!section) return;
  Map& l = *section;
  sim::Lighting& out = scene.lighting;
  out.ambient = l.number("ambient", out.ambient);
  out.brightness = l.number("brightness", out.brightness);
  if (out.ambient < 0 || out.ambient > 10) fail(l.child("ambient"), "must be in [0, 10]");
  if (!(out.brightness > 0 && out.brightness <= 10))
    fail(l.child("brightness"), "must be in (0, 10]");
  eachOf(l, "lights", [&](Map& m) {
    sim::AreaLight a;
    a.centre = {m.number("x", 0.0), m.number("y", 0.0), m.number("z", a.centre.z())};
    if (!(a.centre.z() > 0.3 && a.centre.z() < 100)) fail(m.child("z"), "must be in (0.3, 100) m");
    a.radius_m = m.positive("radius", a.radius_m);
    a.intensity = m.number("intensity", a.intensity);
    if (a.intensity < 0 || a.intensity > 10) fail(m.child("intensity"), "must be in [0, 10]");
    a.temperature_k = m.number("temperature_k", a.temperature_k);
    if (a.temperature_k < 1500 || a.temperature_k > 15000)
      fail(m.child("temperature_k"), "must be in [1500, 15000]");
    a.rgb = sim::lightColour(a.temperature_k);
    out.lights.push_back(a);
  });
  l.done();
}

// `floor_texture: {fine, fine_cell_m, patches, patch_cell_m, seed}`.
void readFloorTexture(Map& top, sim::Scene& scene) {
  std::optional<Map> section = top.section("floor_texture");
  if (!section) return;
  Map& t = *section;
  sim::FloorTexture& f = scene.floor_texture;
  f.fine = t.number("fine", f.fine);
  f.fine_cell_m = t.positive("fine_cell_m", f.fine_cell_m);
  f.patches = t.number("patches", f.patches);
  f.patch_cell_m = t.positive("patch_cell_m", f.patch_cell_m);
  const double seed = t.number("seed", f.seed);
  if (!(seed >= 0 && seed <= 4294967295.0 && seed == std::floor(seed)))
    fail(t.child("seed"), "must be a whole number in 0..4294967295");
  f.seed = static_cast<unsigned>(seed);
  if (f.fine_cell_m < 1e-3 || f.patch_cell_m < 1e-3)
    fail(t.path(), "fine_cell_m and patch_cell_m must be >= 0.001 m");
  if (f.fine < 0 || f.fine > 1 || f.patches < 0 || f.patches > 1)
    fail(t.path(), "fine and patches are amplitudes in [0, 1]");
  t.done();
}

// A solid footprint on the floor and the entry it came from, for the checks.
struct Solid {
  sim::Obstacle shape;
  std::string name;
  std::string entry;  // the file entry it belongs to ("tables[0]" for a top and its legs)
};

sim::Obstacle boxFootprint(const Eigen::Vector2d& c, const Eigen::Vector2d& size, double yaw) {
  sim::Obstacle o;
  o.shape = sim::Obstacle::Shape::kBox;
  o.centre = c;
  o.half = size / 2;
  o.yaw = yaw;
  return o;
}

sim::Obstacle circleFootprint(const Eigen::Vector2d& c, double radius) {
  sim::Obstacle o;
  o.shape = sim::Obstacle::Shape::kCircle;
  o.centre = c;
  o.radius = radius;
  return o;
}

// A mover's walk, for the check that it walks through nothing.
struct MoverPath {
  std::vector<Eigen::Vector2d> waypoints;
  Eigen::Vector2d size;  // its footprint
  std::string name;
};

// What the file itself adds to the world, gathered while its keys are read.
struct FileObjects {
  sim::Scene scene;
  std::vector<sim::Mover> movers;
  std::vector<Solid> solids;  // the file's own, checked against each other
  std::vector<MoverPath> mover_paths;
  std::vector<Eigen::Vector3d> keep_clear;  // (x, y, radius) the random clutter keeps clear of
};

// `base: paper_arena | none`.
std::string readBase(Map& top) {
  std::string base = top.text("base", "none");
  if (base != "none" && base != "paper_arena")
    fail("base", "expected paper_arena or none, got '" + base + "'");
  return base;
}

// `start: {x, y, yaw_deg}`.
void readStart(Map& top, sim::World& w) {
  if (std::optional<Map> s = top.section("start")) {
    w.start = sim::makePose(s->number("x", 0.0), s->number("y", 0.0),
                            degToRad(s->number("yaw_deg", 0.0)));
    s->done();
  }
}

// The floor and its light: `floor`, `floor_extent`, `lighting`, `floor_texture`, `lamp`.
void readFloorAndLight(Map& top, sim::Scene& scene) {
  if (std::optional<Map> f = top.section("floor")) {
    scene.floor.rgb = f->rgb("rgb", scene.floor.rgb);
    scene.floor.color_class = f->text("class", scene.floor.color_class);
    f->done();
  }
  if (top.has("floor_extent"))
    scene.floor_extent = top.points("floor_extent", 3);
  else
    top.take("floor_extent");
  readLighting(top, scene);
  readFloorTexture(top, scene);
  if (std::optional<Map> l = top.section("lamp")) {
    scene.lamp_xy = {l->number("x", 0.0), l->number("y", 0.0)};
    scene.lamp_falloff = l->number("falloff", scene.lamp_falloff);
    if (scene.lamp_falloff < 0) fail("lamp.falloff", "must be >= 0");
    l->done();
  }
}

// What is painted on the floor: `regions` (polygons) and `rings`.
void readFloorMarks(Map& top, sim::Scene& scene) {
  eachOf(top, "regions", [&](Map& m) {
    sim::FloorRegion r;
    r.polygon = m.points("polygon", 3);
    if (sim::polygonArea(r.polygon) < 1e-6)
      fail(m.child("polygon"), "has no area (a degenerate shape)");
    r.surface = surfaceOf(m, {236, 236, 236}, "white", "");
    scene.regions.push_back(r);
  });
  eachOf(top, "rings", [&](Map& m) {
    sim::FloorRegion r;
    const Eigen::Vector2d c = m.xy("centre");
    const double radius = m.positive("radius", 0.75), width = m.positive("width", 0.05);
    if (width >= 2 * radius) fail(m.child("width"), "must be less than twice the radius");
    r.ring = sim::FloorRing{c, radius - 0.5 * width, radius + 0.5 * width};
    r.surface = surfaceOf(m, {236, 236, 236}, "white", "stripe");
    scene.regions.push_back(r);
  });
}

// One entry of `tables`: a top on four legs at its corners. The robot walks
// under the top if it is higher than the robot; the legs are thin poles.
void addTable(Map& m, const sim::RobotOptions& robot, FileObjects& file) {
  const Eigen::Vector2d c = m.xy("centre");
  const std::vector<double> size = m.numbers("size", 2, true);
  if (!(size[0] > 0 && size[1] > 0)) fail(m.child("size"), "sizes must be > 0");
  const double height = m.positive("height", 0.35);
  const double top_thickness = m.positive("top_thickness", 0.03);
  const double leg = m.positive("leg_radius", 0.012);
  const double yaw = degToRad(m.number("yaw_deg", 0.0));
  if (top_thickness >= height) fail(m.child("top_thickness"), "must be less than the height");
  if (2 * leg >= std::min(size[0], size[1])) fail(m.child("leg_radius"), "legs wider than the top");
  const sim::Surface s = surfaceOf(m, {150, 120, 100}, "unknown", "unknown_obstacle");
  sim::Box top_box;
  top_box.centre = c;
  top_box.size = {size[0], size[1], top_thickness};
  top_box.yaw = yaw;
  top_box.z_min = height - top_thickness;
  top_box.surface = s;
  file.scene.boxes.push_back(top_box);
  if (top_box.z_min < robot.height_m)
    file.solids.push_back(
        {boxFootprint(c, {size[0], size[1]}, yaw), m.path() + " (its top)", m.path()});
  const double cs = std::cos(yaw), sn = std::sin(yaw);
  for (const Eigen::Vector2d& k : {Eigen::Vector2d(1, 1), Eigen::Vector2d(-1, 1),
                                   Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, -1)}) {
    const Eigen::Vector2d local(k.x() * (size[0] / 2 - leg), k.y() * (size[1] / 2 - leg));
    sim::Cylinder l;
    l.centre =
        c + Eigen::Vector2d(cs * local.x() - sn * local.y(), sn * local.x() + cs * local.y());
    l.radius = leg;
    l.height = height - top_thickness;
    l.surface = s;
    file.solids.push_back({circleFootprint(l.centre, leg), m.path() + " (a leg)", m.path()});
    file.scene.cylinders.push_back(l);
  }
}

// The objects that stand still: `boxes`, `cylinders`, `balls`, `tables`. Each
// one the robot can hit is a solid for the checks.
void readObjects(Map& top, const sim::RobotOptions& robot, FileObjects& file) {
  eachOf(top, "boxes", [&](Map& m) {
    sim::Box b;
    b.centre = m.xy("centre");
    const std::vector<double> size = m.numbers("size", 3, true);
    for (double v : size)
      if (!(v > 0)) fail(m.child("size"), "sizes must be > 0 (a degenerate shape)");
    b.size = {size[0], size[1], size[2]};
    b.yaw = degToRad(m.number("yaw_deg", 0.0));
    b.z_min = m.number("z_min", 0.0);
    if (b.z_min < 0) fail(m.child("z_min"), "must be >= 0 (the floor is z = 0)");
    b.surface = surfaceOf(m, {110, 60, 140}, "unknown", "unknown_obstacle");
    if (b.z_min < robot.height_m)
      file.solids.push_back({boxFootprint(b.centre, b.size.head<2>(), b.yaw), m.path(), m.path()});
    file.scene.boxes.push_back(b);
  });
  eachOf(top, "cylinders", [&](Map& m) {
    sim::Cylinder c;
    c.centre = m.xy("centre");
    c.radius = m.positive("radius", 0.05);
    c.height = m.positive("height", 0.2);
    c.surface = surfaceOf(m, {60, 60, 66}, "unknown", "unknown_obstacle");
    file.solids.push_back({circleFootprint(c.centre, c.radius), m.path(), m.path()});
    file.scene.cylinders.push_back(c);
  });
  eachOf(top, "balls", [&](Map& m) {
    sim::Sphere s;
    const Eigen::Vector2d c = m.xy("centre");
    s.radius = m.positive("radius", 0.04);
    s.centre = {c.x(), c.y(), s.radius};
    s.surface = surfaceOf(m, {250, 120, 30}, "orange", "ball");
    file.solids.push_back({circleFootprint(c, s.radius), m.path(), m.path()});
    file.scene.spheres.push_back(s);
  });
  eachOf(top, "tables", [&](Map& m) { addTable(m, robot, file); });
}

// `movers`: robots walking their waypoints; the random clutter keeps clear of
// the waypoints.
void readMovers(Map& top, FileObjects& file) {
  eachOf(top, "movers", [&](Map& m) {
    sim::Box b;
    const std::vector<double> size = m.numbers("size", 3, false);
    b.size = size.empty() ? Eigen::Vector3d(0.28, 0.16, 0.22)
                          : Eigen::Vector3d(size[0], size[1], size[2]);
    if (!(b.size.minCoeff() > 0)) fail(m.child("size"), "sizes must be > 0 (a degenerate shape)");
    sim::Mover mv;
    mv.waypoints = m.points("waypoints", 2);
    mv.speed_mps = m.positive("speed_mps", 0.1);
    b.centre = mv.waypoints[0];
    b.surface = surfaceOf(m, {200, 30, 40}, "red", "red_robot");
    mv.box = static_cast<int>(file.scene.boxes.size());
    file.scene.boxes.push_back(b);
    file.movers.push_back(mv);
    file.mover_paths.push_back({mv.waypoints, b.size.head<2>(), m.path()});
    for (const Eigen::Vector2d& p : mv.waypoints) file.keep_clear.emplace_back(p.x(), p.y(), 0.5);
  });
}

// `clutter: {obstacles, moving_robots, robots_and_ball, mats}`: the paper arena's
// random objects (none without the section).
sim::ArenaOptions readClutter(Map& top, const std::string& base, unsigned seed) {
  sim::ArenaOptions arena;
  arena.robot_x = arena.robot_y = arena.robot_yaw = 0.0;  // the world's frame is the arena's
  arena.clutter_seed = seed;
  arena.clutter = false;
  arena.obstacles = 0;
  if (std::optional<Map> c = top.section("clutter")) {
    if (base != "paper_arena") fail("clutter", "random clutter needs base: paper_arena");
    arena.clutter = true;
    arena.obstacles = c->count("obstacles", sim::ArenaOptions{}.obstacles);
    if (arena.obstacles > sim::kMaxObstacles)
      fail(c->child("obstacles"),
           "at most " + std::to_string(sim::kMaxObstacles) + " (the arena holds no more)");
    arena.moving_robots = c->count("moving_robots", 0);
    if (arena.moving_robots > sim::kMaxMovingRobots)
      fail(c->child("moving_robots"), "at most " + std::to_string(sim::kMaxMovingRobots));
    arena.robots_and_ball = c->flag("robots_and_ball", true);
    arena.mats = c->count("mats", 0);
    if (arena.mats > sim::kMaxMats)
      fail(c->child("mats"), "at most " + std::to_string(sim::kMaxMats));
    c->done();
  }
  return arena;
}

// The arena's walls and goals the robot can hit, for the checks.
std::vector<Solid> arenaSolids(const sim::Scene& arena, const sim::RobotOptions& robot) {
  std::vector<Solid> solids;
  for (const sim::Box& b : arena.boxes) {
    if (b.z_min < robot.height_m && b.surface.object_type == "wall")
      solids.push_back(
          {boxFootprint(b.centre, b.size.head<2>(), b.yaw), "the arena's wall", "base"});
    if (b.z_min < robot.height_m &&
        (b.surface.object_type == "cyan_goal" || b.surface.object_type == "yellow_goal"))
      solids.push_back({boxFootprint(b.centre, b.size.head<2>(), b.yaw), "a goal", "base"});
  }
  return solids;
}

// base: paper_arena. The arena (with its random clutter clear of the file's
// objects), then the file's objects added to it; the file's floor and lamp
// replace the arena's if it has them. Returns the arena's solids.
std::vector<Solid> buildOnPaperArena(const YAML::Node& root, const sim::RobotOptions& robot,
                                     sim::ArenaOptions arena, FileObjects& file, sim::World& w) {
  const sim::Scene& scene = file.scene;
  if (!scene.floor_extent.empty())
    fail("floor_extent", "the paper_arena base has its own (4.2 m x 2.7 m); remove it");
  for (const Solid& s : file.solids) {
    const double r =
        s.shape.shape == sim::Obstacle::Shape::kCircle ? s.shape.radius : s.shape.half.norm();
    // Random objects are up to ~0.2 m from centre to corner.
    file.keep_clear.emplace_back(s.shape.centre.x(), s.shape.centre.y(), r + 0.3);
  }
  arena.keep_clear = file.keep_clear;
  sim::World a = sim::paperWorld(arena);
  std::vector<Solid> base_solids = arenaSolids(a.scene, robot);
  const int offset = static_cast<int>(a.scene.boxes.size());
  w.free_area = a.free_area;
  for (sim::Mover& m : file.movers) m.box += offset;
  a.scene.boxes.insert(a.scene.boxes.end(), scene.boxes.begin(), scene.boxes.end());
  a.scene.cylinders.insert(a.scene.cylinders.end(), scene.cylinders.begin(), scene.cylinders.end());
  a.scene.spheres.insert(a.scene.spheres.end(), scene.spheres.begin(), scene.spheres.end());
  if (root["floor"]) {
    // What the arena labels as its floor (its mats) is the file's floor, before
    // the file's own regions join it.
    for (sim::FloorRegion& r : a.scene.regions)
      if (r.surface.color_class == a.scene.floor.color_class)
        r.surface.color_class = scene.floor.color_class;
    a.scene.floor = scene.floor;
  }
  a.scene.regions.insert(a.scene.regions.end(), scene.regions.begin(), scene.regions.end());
  if (root["lamp"]) {
    a.scene.lamp_xy = scene.lamp_xy;
    a.scene.lamp_falloff = scene.lamp_falloff;
  }
  a.scene.lighting = scene.lighting;
  a.scene.floor_texture = scene.floor_texture;
  w.scene = a.scene;
  w.movers = a.movers;
  w.movers.insert(w.movers.end(), file.movers.begin(), file.movers.end());
  return base_solids;
}

// base: none. The file's objects are the world; it must give its floor.
void buildOnOwnFloor(const FileObjects& file, sim::World& w) {
  if (file.scene.floor_extent.empty())
    fail("floor_extent", "missing: a world without a base needs its floor's polygon");
  if (sim::polygonArea(file.scene.floor_extent) < 1e-6) fail("floor_extent", "has no area");
  w.scene = file.scene;
  w.movers = file.movers;
}

// The file's solids must not overlap each other (a table's top and legs
// excepted) nor the base's.
void checkOverlaps(const std::vector<Solid>& solids, const std::vector<Solid>& base_solids) {
  for (std::size_t i = 0; i < solids.size(); ++i) {
    for (std::size_t j = i + 1; j < solids.size(); ++j) {
      if (solids[i].entry == solids[j].entry) continue;  // one table's top and legs
      // Touching is fine (walls joined at a corner); overlapping is a mistake.
      if (sim::separation(solids[i].shape, solids[j].shape) < -1e-9)
        fail(solids[i].name, "overlaps " + solids[j].name);
    }
    for (const Solid& b : base_solids) {
      if (sim::separation(solids[i].shape, b.shape) < -1e-9)
        fail(solids[i].name, "overlaps " + b.name);
    }
  }
}

// No solid on the robot's footprint at the start.
void checkStartClear(const std::vector<Solid>& all, const Eigen::Isometry2d& start,
                     const sim::RobotOptions& robot) {
  for (const Solid& s : all) {
    if (sim::clearance(s.shape, start, robot.length_m, robot.width_m) <= 0.0)
      fail(s.name, "overlaps the robot's start (" + Map::fmt(start.translation().x()) + ", " +
                       Map::fmt(start.translation().y()) + "): move it or the start");
  }
}

// Each mover's footprint, every 5 cm along its closed walk, must touch no solid
// (of those near the leg: the walk may be long, the world full).
void checkMoverPaths(const std::vector<MoverPath>& mover_paths, const std::vector<Solid>& all) {
  std::vector<const Solid*> near;
  for (const auto& [path, size, name] : mover_paths) {
    for (std::size_t k = 0; k < path.size(); ++k) {
      const Eigen::Vector2d a = path[k], b = path[(k + 1) % path.size()];
      const double reach = 0.5 * size.norm() + 0.05;
      near.clear();
      for (const Solid& o : all) {
        const double r = o.shape.shape == sim::Obstacle::Shape::kCircle ? o.shape.radius
                                                                         : o.shape.half.norm();
        const Eigen::Vector2d ab = b - a;
        const double t = ab.squaredNorm() > 0
                             ? std::clamp((o.shape.centre - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0)
                             : 0.0;
        if ((a + t * ab - o.shape.centre).norm() <= r + reach) near.push_back(&o);
      }
      if (near.empty()) continue;
      const int steps = std::max(1, static_cast<int>((b - a).norm() / 0.05));
      for (int s = 0; s <= steps; ++s) {
        const sim::Obstacle at = boxFootprint(a + (b - a) * (double(s) / steps), size,
                                              std::atan2((b - a).y(), (b - a).x()));
        for (const Solid* po : near) {
          const Solid& o = *po;
          if (sim::separation(at, o.shape) <= 0.0)
            fail(name, "walks through " + o.name + " near (" + Map::fmt(at.centre.x()) + ", " +
                           Map::fmt(at.centre.y()) + ")");
        }
      }
    }
  }
}

// Outside the floor the robot cannot start.
void checkStartOnFloor(const sim::World& w) {
  if (w.scene.floor_extent.empty()) return;
  const std::vector<Eigen::Vector2d>& p = w.free_area.empty() ? w.scene.floor_extent : w.free_area;
  const bool inside = sim::insidePolygon(p, w.start.translation());
  if (!inside) fail("start", "is outside the floor");
}

LoadedWorld build(const YAML::Node& root, unsigned seed, const sim::RobotOptions& robot) {
  LoadedWorld out;
  sim::World& w = out.world;
  Map top(root, "");
  const std::string base = readBase(top);
  // The start first: the random clutter keeps clear of it.
  readStart(top, w);
  FileObjects file;
  const Eigen::Vector2d start = w.start.translation();
  file.keep_clear.emplace_back(start.x(), start.y(), 0.45);
  readFloorAndLight(top, file.scene);
  readFloorMarks(top, file.scene);
  readObjects(top, robot, file);
  readMovers(top, file);
  const sim::ArenaOptions arena = readClutter(top, base, seed);
  top.done();

  // The base world, then the file's objects added to it.
  std::vector<Solid> base_solids;
  if (base == "paper_arena") {
    base_solids = buildOnPaperArena(root, robot, arena, file, w);
  } else {
    buildOnOwnFloor(file, w);
  }

  // The limits, then the checks: shapes that overlap, an object on the start, a
  // walk through something.
  for (const std::vector<Eigen::Vector2d>* polygon : {&w.scene.floor_extent, &w.free_area}) {
    if (polygon->empty()) continue;
    Eigen::Vector2d lo = polygon->front(), hi = polygon->front();
    for (const Eigen::Vector2d& p : *polygon) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    if ((hi - lo).maxCoeff() > kMaxFloorSpanM)
      fail(polygon == &w.free_area ? "free_area" : "floor_extent",
           "the floor must fit in a " + Map::fmt(kMaxFloorSpanM) + " m square");
  }
  if (file.solids.size() + base_solids.size() > kMaxSolids)
    fail("objects", "a world holds at most " + std::to_string(kMaxSolids) + " solid objects, this one " +
                 std::to_string(file.solids.size() + base_solids.size()));
  for (const MoverPath& m : file.mover_paths) {
    for (const Eigen::Vector2d& p : m.waypoints) {
      if (!w.scene.floor_extent.empty() && !sim::insidePolygon(w.scene.floor_extent, p))
        fail(m.name, "a waypoint lies outside the floor");
    }
  }
  checkOverlaps(file.solids, base_solids);
  std::vector<Solid> all = file.solids;
  all.insert(all.end(), base_solids.begin(), base_solids.end());
  checkStartClear(all, w.start, robot);
  checkMoverPaths(file.mover_paths, all);
  checkStartOnFloor(w);
  const int own_movers = static_cast<int>(file.movers.size());
  if (base == "paper_arena" && arena.clutter &&
      static_cast<int>(w.movers.size()) - own_movers < arena.moving_robots) {
    out.warnings.push_back("clutter.moving_robots: only " +
                           std::to_string(w.movers.size() - file.movers.size()) + " of " +
                           std::to_string(arena.moving_robots) +
                           " walking robots found a free line; placed those");
  }
  return out;
}

}  // namespace

Result<LoadedWorld> parseWorld(const std::string& yaml, const std::string& origin, unsigned seed,
                               const sim::RobotOptions& robot) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    return Error{origin + ": not valid YAML: " + e.msg};
  }
  if (!root || root.IsNull()) return Error{origin + ": empty world file"};
  try {
    return build(root, seed, robot);
  } catch (const YamlError& e) {
    return Error{origin + ": " + e.what()};
  }
}

Result<LoadedWorld> loadWorld(const std::string& path, unsigned seed,
                              const sim::RobotOptions& robot) {
  Result<std::string> text = readFileBytes(path);
  if (!text) return Error{text.error()};
  return parseWorld(*text, path, seed, robot);
}

}  // namespace vsonar::io
