#include "vsonar/sim/hard_scene.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "training_frames.hpp"
#include "vsonar/angles.hpp"
#include "vsonar/scan_lines.hpp"
#include "vsonar/training.hpp"

namespace vsonar::sim {

std::vector<Eigen::Vector2d> rectangle(const Eigen::Vector2d& c, double length, double width,
                                       double yaw) {
  const Eigen::Vector2d a(std::cos(yaw), std::sin(yaw)), n(-a.y(), a.x());
  const Eigen::Vector2d l = 0.5 * length * a, w = 0.5 * width * n;
  return {c - l - w, c + l - w, c + l + w, c - l + w};
}

const std::array<Eigen::Vector3d, 6>& matColours() {
  static const std::array<Eigen::Vector3d, 6> colours = {
      Eigen::Vector3d(120, 120, 118), Eigen::Vector3d(190, 170, 130),
      Eigen::Vector3d(90, 105, 130),  Eigen::Vector3d(40, 90, 50),
      Eigen::Vector3d(110, 80, 60),   Eigen::Vector3d(170, 170, 165)};
  return colours;
}

// Random draws are named before they are used together: C++ leaves the order
// of a call's arguments open, and a scene must be the same on every compiler
// (each is named in the order GCC drew them as arguments, right to left, so
// the scenes are those made before).
namespace {

class Draw {
 public:
  explicit Draw(unsigned seed) : rng_(seed) {}
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }
  int integer(int a, int b) { return b <= a ? a : std::uniform_int_distribution<int>(a, b)(rng_); }
  bool chance(double p) { return uniform(0, 1) < p; }
  unsigned seed() { return static_cast<unsigned>(rng_()); }
  std::mt19937& rng() { return rng_; }

 private:
  std::mt19937 rng_;
};

// An independent stream per part of a scene: switching one effect off (no
// mats, say) leaves every other part of the scene as it was.
unsigned stream(unsigned seed, unsigned part) {
  return seed * 0x9E3779B1u + part * 0x85EBCA77u + 1u;
}

Eigen::Vector3d clampRgb(const Eigen::Vector3d& c) { return c.cwiseMax(0.0).cwiseMin(255.0); }

// HSV (h in degrees, s and v in 0..1) → RGB 0..255.
Eigen::Vector3d hsv(double h, double s, double v) {
  h = std::fmod(std::fmod(h, 360.0) + 360.0, 360.0) / 60.0;
  const int i = static_cast<int>(h);
  const double f = h - i, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  const double rgb[6][3] = {{v, t, p}, {q, v, p}, {p, v, t}, {p, q, v}, {t, p, v}, {v, p, q}};
  return 255.0 * Eigen::Vector3d(rgb[i % 6][0], rgb[i % 6][1], rgb[i % 6][2]);
}

// The part of segment p + t d, t in [t0, t1], inside |x| <= hx, |y| <= hy.
bool clipToRect(const Eigen::Vector2d& p, const Eigen::Vector2d& d, double hx, double hy,
                double& t0, double& t1) {
  for (int axis = 0; axis < 2; ++axis) {
    const double lim = axis == 0 ? hx : hy;
    if (std::abs(d[axis]) < 1e-12) {
      if (std::abs(p[axis]) > lim) return false;
      continue;
    }
    double a = (-lim - p[axis]) / d[axis], b = (lim - p[axis]) / d[axis];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  return t1 > t0;
}

Box makeBox(const Eigen::Vector2d& c, const Eigen::Vector3d& size, double yaw, double z_min,
            Surface s) {
  Box b;
  b.centre = c;
  b.size = size;
  b.yaw = yaw;
  b.z_min = z_min;
  b.surface = std::move(s);
  return b;
}

// The bounding box of a scene's floor (its extent, else around the origin).
void floorBounds(const Scene& s, Eigen::Vector2d& lo, Eigen::Vector2d& hi) {
  if (s.floor_extent.empty()) {
    lo = {-2.5, -2.5};
    hi = {2.5, 2.5};
    return;
  }
  lo = hi = s.floor_extent.front();
  for (const Eigen::Vector2d& p : s.floor_extent) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
}

// Distance from floor point p to the nearest solid's footprint (boxes lower
// than 0.3 m above the floor, cylinders, balls).
double distanceToSolids(const Scene& s, const Eigen::Vector2d& p) {
  double d = 1e9;
  for (const Box& b : s.boxes) {
    if (b.z_min > 0.3) continue;
    const double c = std::cos(b.yaw), sn = std::sin(b.yaw);
    const Eigen::Vector2d q = p - b.centre;
    const Eigen::Vector2d l(c * q.x() + sn * q.y(), -sn * q.x() + c * q.y());
    const Eigen::Vector2d e(std::abs(l.x()) - 0.5 * b.size.x(), std::abs(l.y()) - 0.5 * b.size.y());
    d = std::min(d, e.cwiseMax(0.0).norm() + std::min(std::max(e.x(), e.y()), 0.0));
  }
  for (const Cylinder& cy : s.cylinders) d = std::min(d, (p - cy.centre).norm() - cy.radius);
  for (const Sphere& sp : s.spheres) d = std::min(d, (p - sp.centre.head<2>()).norm() - sp.radius);
  return d;
}

// The head turned and the camera shaken on its mount; noise, exposure and
// white balance of the camera.
void randomCamera(HardScene& hs, const Eigen::Isometry3d& mount, double pan, Draw& draw,
                  const HardSceneOptions& o) {
  const double deg = kDeg;
  const double tilt = draw.uniform(-o.max_tilt_jitter_deg, o.max_tilt_jitter_deg) * deg;
  const double roll = draw.uniform(-o.max_roll_jitter_deg, o.max_roll_jitter_deg) * deg;
  hs.robot_T_camera = Eigen::Isometry3d(Eigen::AngleAxisd(pan, Eigen::Vector3d::UnitZ())) * mount *
                      Eigen::Isometry3d(Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY())) *
                      Eigen::Isometry3d(Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
  RenderOptions& r = hs.render;
  r = RenderOptions{};
  r.noise_sigma = draw.uniform(o.min_noise, std::max(o.min_noise, o.max_noise));
  r.shot_noise = draw.uniform(0.3, 1.0);
  r.seed = draw.seed();
  hs.auto_exposure = draw.chance(o.auto_exposure_share);
  if (hs.auto_exposure) {
    // What the automatic camera sets is multiplied by these: it lags behind.
    r.exposure = 1.0 + draw.uniform(-o.max_exposure_lag, o.max_exposure_lag);
    for (int c = 0; c < 3; ++c)
      r.white_balance[c] =
          1.0 + draw.uniform(-o.max_white_balance_error, o.max_white_balance_error);
  }
}

// Somewhere on the free area, at least `clear_m` from anything solid.
Eigen::Isometry2d randomPose(const World& w, Draw& draw, double clear_m) {
  const std::vector<Eigen::Vector2d>& area =
      w.free_area.empty() ? w.scene.floor_extent : w.free_area;
  Eigen::Vector2d lo(-2, -2), hi(2, 2);
  if (!area.empty()) {
    lo = hi = area.front();
    for (const Eigen::Vector2d& p : area) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  for (int tries = 0; tries < 2000; ++tries) {
    const double y = draw.uniform(lo.y(), hi.y()), x = draw.uniform(lo.x(), hi.x());
    const Eigen::Vector2d p(x, y);
    if (!area.empty() && !insidePolygon(area, p)) continue;
    if (distanceToSolids(w.scene, p) < clear_m) continue;
    return makePose(p.x(), p.y(), draw.uniform(-kPi, kPi));
  }
  return w.start;
}

}  // namespace

HardSceneOptions HardSceneOptions::easy() {
  HardSceneOptions o;
  o.floor_colour_jitter = 0.0;
  o.floor_texture = false;
  o.max_mats = 0;
  o.min_lines = o.max_lines = 0;
  o.ring_share = 0.0;
  o.line_along_view = o.border_lines = false;
  o.max_tape = 0;
  o.hard_colours = false;
  o.min_lights = o.max_lights = 0;
  o.sun_share = 0.0;
  o.min_brightness = o.max_brightness = 1.0;
  o.auto_exposure_share = 0.0;
  o.max_head_pan_deg = 30;
  o.max_tilt_jitter_deg = o.max_roll_jitter_deg = 0.0;
  return o;
}

const std::vector<std::string>& Effects::names() {
  static const std::vector<std::string> n = {
      "shadows",   "lights", "sun",        "brightness",   "colour",      "texture",
      "mats",      "lines",  "tape",       "hard-colours", "auto-camera", "light-changes",
      "antialias", "blur",   "vignetting", "gamma",        "noise"};
  return n;
}

Result<Effects> Effects::without(const std::vector<std::string>& names) {
  Effects e;
  bool* flags[] = {&e.shadows,     &e.lights,        &e.sun,       &e.brightness, &e.colour,
                   &e.texture,     &e.mats,          &e.lines,     &e.tape,       &e.hard_colours,
                   &e.auto_camera, &e.light_changes, &e.antialias, &e.blur,       &e.vignetting,
                   &e.gamma,       &e.noise};
  static_assert(sizeof(flags) / sizeof(flags[0]) == 17, "one flag per name");
  const std::vector<std::string>& known = Effects::names();
  for (const std::string& name : names) {
    if (name == "all") {
      for (bool* f : flags) *f = false;
      e.plain = true;
      continue;
    }
    const auto it = std::find(known.begin(), known.end(), name);
    if (it == known.end()) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      return Error{"unknown effect '" + name + "' (known: " + list + ", all)"};
    }
    *flags[it - known.begin()] = false;
  }
  return e;
}

void Effects::apply(HardSceneOptions& o) const {
  if (!lights) o.min_lights = o.max_lights = 0;
  if (!lights || !sun) o.sun_share = 0.0;
  if (!brightness) o.min_brightness = o.max_brightness = 1.0;
  if (!colour) {
    o.min_temperature_k = o.max_temperature_k = 6500.0;
    o.floor_colour_jitter = 0.0;
  }
  if (!texture) o.floor_texture = false;
  if (!mats) o.max_mats = 0;
  if (!lines) {
    o.min_lines = o.max_lines = 0;
    o.ring_share = 0.0;
    o.line_along_view = o.border_lines = false;
  }
  if (!tape) o.max_tape = 0;
  if (!hard_colours) o.hard_colours = false;
  if (!auto_camera) o.auto_exposure_share = 0.0;
  if (!noise) o.min_noise = o.max_noise = 0.0;
}

void Effects::apply(RenderOptions& o) const {
  if (plain) {  // the first simulator's renderer, read noise and all
    const unsigned seed = o.seed;
    o = RenderOptions::plain();
    o.seed = seed;
    return;
  }
  if (!shadows) o.shadows = false;
  if (!texture) o.floor_texture = false;
  if (!antialias) o.antialias = false;
  if (!blur) o.blur = 0.0;
  if (!vignetting) o.vignetting = 0.0;
  if (!gamma) o.gamma = 1.0;
  if (!noise) o.noise_sigma = o.shot_noise = 0.0;
}

Result<SceneRoles> SceneRoles::fromConfig(const Config& config) {
  SceneRoles r;
  if (config.objects.floor_classes.empty())
    return Error{"objects.floor_classes: random scenes need at least one floor class"};
  r.floor_classes = config.objects.floor_classes;
  const int unknown = unknownClassId(config.colors);
  if (unknown < 0 || unknown >= static_cast<int>(config.colors.classes.size()))
    return Error{"colors: random scenes need an unknown class"};
  const std::string unknown_name = config.colors.classes[static_cast<std::size_t>(unknown)].name;
  std::string obstacle_type = "unknown_obstacle";
  for (const ObjectRule& rule : config.objects.types) {
    if (rule.best == unknown_name) {
      obstacle_type = rule.name;
      break;
    }
  }
  r.obstacle = {unknown_name, obstacle_type};
  auto byType = [&](const std::string& name) -> SurfaceRole {
    const int id = objectTypeId(config.objects, name);
    if (id >= 0) return {config.objects.types[static_cast<std::size_t>(id)].best, name};
    return {unknown_name, name};
  };
  r.wall = byType("wall");
  if (objectTypeId(config.objects, "stripe") >= 0)
    r.line = byType("stripe");
  else if (!config.objects.ignore_classes.empty())
    r.line = {config.objects.ignore_classes.front(), "line"};
  else
    r.line = {unknown_name, "line"};
  r.tape = classId(config.colors, "tape") >= 0 ? SurfaceRole{"tape", "tape"}
                                               : SurfaceRole{unknown_name, "tape"};
  r.red_robot = byType("red_robot");
  r.blue_robot = byType("blue_robot");
  r.ball = byType("ball");
  r.cyan_goal = byType("cyan_goal");
  r.yellow_goal = byType("yellow_goal");
  return r;
}

namespace {

// The sun, low in the sky beyond a wall with windows beside the field: its light
// falls in as sharp bright patches (the wall and the windows' frames are
// shadow casters, never seen).
void addSun(Scene& scene, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, unsigned seed,
            const HardSceneOptions& o) {
  Draw sun(stream(seed, 9));
  if (!(o.sun_share > 0) || !sun.chance(o.sun_share)) return;
  const Eigen::Vector2d mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
  const double az = sun.uniform(-kPi, kPi), el = degToRad(sun.uniform(25, 50));
  const Eigen::Vector2d dir(std::cos(az), std::sin(az)), along(-dir.y(), dir.x());
  constexpr double kFar = 40.0;
  AreaLight L;
  L.centre = Eigen::Vector3d(mid.x(), mid.y(), 0) +
             kFar * Eigen::Vector3d(std::cos(el) * dir.x(), std::cos(el) * dir.y(), std::sin(el));
  L.radius_m = kFar * std::tan(degToRad(0.27));  // the sun's disc: sharp shadows
  L.shadow_samples = 4;
  L.temperature_k = sun.uniform(5000, 6000);
  L.rgb = lightColour(L.temperature_k);
  // Under it the floor would get intensity; in the room, intensity · sin⁴(elevation).
  L.intensity = sun.uniform(0.8, 1.6) / std::pow(std::sin(el), 4);
  // The wall: beyond the field's edge on the sun's side, 3.5 m high, with 1-3
  // windows (sill 0.3-1 m, top 1.6-2.4 m) divided by 5 cm frames.
  const double dist = std::abs(half.x() * dir.x()) + std::abs(half.y() * dir.y()) + 0.4;
  const Eigen::Vector2d base = mid + dist * dir;
  const double span = 2 * half.norm() + 2.0, height = 3.5, thick = 0.1;
  auto wallBox = [&](double a, double b, double z0, double z1) {
    if (b - a < 1e-3 || z1 - z0 < 1e-3) return;
    Box box;
    box.centre = base + 0.5 * (a + b) * along;
    box.size = {thick, b - a, z1 - z0};
    box.yaw = az;
    box.z_min = z0;
    scene.shadow_casters.push_back(box);
  };
  const int windows = sun.integer(1, 3);
  double at = -0.5 * span, open = 0.0;
  const double slot = span / windows;
  for (int k = 0; k < windows; ++k) {
    const double width = sun.uniform(0.6, 1.5);
    const double a = -0.5 * span + k * slot + sun.uniform(0.0, std::max(0.0, slot - width));
    const double b = a + width, sill = sun.uniform(0.3, 1.0), top = sun.uniform(1.6, 2.4);
    wallBox(at, a, 0.0, height);
    wallBox(a, b, 0.0, sill);
    wallBox(a, b, top, height);
    const double pane = sun.uniform(0.3, 0.6);
    for (double m = a + pane; m < b - 0.1; m += pane) wallBox(m - 0.025, m + 0.025, sill, top);
    open += width * (top - sill);
    at = b;
  }
  wallBox(at, 0.5 * span, 0.0, height);
  L.object_share = std::clamp(open / (span * height), 0.05, 1.0);
  scene.lighting.lights.push_back(L);
}

}  // namespace

void addRandomLighting(Scene& scene, unsigned seed, const HardSceneOptions& o) {
  Draw draw(seed);
  if (o.floor_texture && scene.floor_texture.fine == 0 && scene.floor_texture.patches == 0) {
    scene.floor_texture.fine = draw.uniform(0.03, 0.08);
    scene.floor_texture.patches = draw.uniform(0.1, 0.25);
    scene.floor_texture.seed = draw.seed();
  }
  if (!scene.lighting.lights.empty() || o.max_lights <= 0) return;
  Eigen::Vector2d lo, hi;
  floorBounds(scene, lo, hi);
  const int n = draw.integer(std::max(1, o.min_lights), std::max(1, o.max_lights));
  const bool one_colour = draw.chance(0.5);
  const double t0 = draw.uniform(o.min_temperature_k, o.max_temperature_k);
  const double total = draw.uniform(0.7, 1.0);
  std::vector<double> weight(static_cast<std::size_t>(n));
  double sum = 0;
  for (double& w : weight) sum += (w = draw.uniform(0.3, 1.0));
  Eigen::Vector3d mean_colour(0, 0, 0);
  for (int i = 0; i < n; ++i) {
    AreaLight L;
    if (i > 0 && draw.chance(0.25)) {
      // A window: low, beside the field, large and cool (long soft shadows).
      const int side = draw.integer(0, 3);
      const double y = draw.uniform(lo.y(), hi.y()), x = draw.uniform(lo.x(), hi.x());
      Eigen::Vector2d p(x, y);
      if (side == 0) p.x() = lo.x() - 0.4;
      if (side == 1) p.x() = hi.x() + 0.4;
      if (side == 2) p.y() = lo.y() - 0.4;
      if (side == 3) p.y() = hi.y() + 0.4;
      L.centre = {p.x(), p.y(), draw.uniform(1.1, 1.6)};
      L.radius_m = draw.uniform(0.5, 0.8);
      L.temperature_k = draw.uniform(std::max(o.min_temperature_k, 5500.0),
                                     std::max(o.max_temperature_k, 5500.0));
    } else {
      L.centre = {draw.uniform(lo.x() - 0.3, hi.x() + 0.3),
                  draw.uniform(lo.y() - 0.3, hi.y() + 0.3), draw.uniform(1.6, 3.0)};
      L.radius_m = draw.uniform(0.1, 0.5);
      L.temperature_k = one_colour ? t0 : draw.uniform(o.min_temperature_k, o.max_temperature_k);
    }
    L.rgb = lightColour(L.temperature_k);
    L.intensity = total * weight[static_cast<std::size_t>(i)] / sum * n / std::sqrt(n);
    mean_colour += L.rgb;
    scene.lighting.lights.push_back(L);
  }
  mean_colour /= n;
  addSun(scene, lo, hi, seed, o);
  scene.lighting.ambient = draw.uniform(0.08, 0.3);
  scene.lighting.ambient_rgb = mean_colour;
  scene.lighting.brightness =
      draw.uniform(o.min_brightness, std::max(o.min_brightness, o.max_brightness));
}

HardScene randomHardScene(const SceneRoles& roles, const Eigen::Isometry3d& mount, unsigned seed,
                          const HardSceneOptions& o) {
  Draw draw(stream(seed, 1));  // the field, the light, where the robot stands and looks
  Draw objects(stream(seed, 2)), mat_draw(stream(seed, 3)), line_draw(stream(seed, 4)),
      tape_draw(stream(seed, 5)), camera_draw(stream(seed, 6)), colours(stream(seed, 7));
  HardScene hs;
  World& w = hs.world;
  Scene& s = w.scene;
  const double hl = 0.5 * draw.uniform(o.min_length_m, std::max(o.min_length_m, o.max_length_m));
  const double hw = 0.5 * draw.uniform(o.min_width_m, std::max(o.min_width_m, o.max_width_m));
  const double thick = draw.uniform(0.05, 0.1), wall_h = draw.uniform(0.1, 0.45);
  s.floor_extent = {{-hl - thick, -hw - thick},
                    {hl + thick, -hw - thick},
                    {hl + thick, hw + thick},
                    {-hl - thick, hw + thick}};
  w.free_area = {{-hl, -hw}, {hl, -hw}, {hl, hw}, {-hl, hw}};
  // The carpet: the paper's green, jittered per scene.
  const double j = o.floor_colour_jitter;
  Eigen::Vector3d carpet(60, 140, 70);
  carpet *= 1.0 + draw.uniform(-j, j);
  for (int c = 0; c < 3; ++c) carpet[c] *= 1.0 + 0.5 * draw.uniform(-j, j);
  s.floor = Surface(clampRgb(carpet), roles.floor_classes.front(), "");
  const double grey = draw.uniform(90, 140);
  s.outside = Surface({grey, grey * 0.95, grey * 0.9}, roles.obstacle.color_class,
                      roles.obstacle.object_type, TruthKind::kObstacle);
  // Walls, off-white, and the goals behind gaps in the short walls.
  auto offWhiteOf = [](Draw& d, double lo, double hi) {
    const double v = d.uniform(lo, hi);
    const double b = v + d.uniform(-8, 8), g = v + d.uniform(-8, 8), r = v + d.uniform(-8, 8);
    return clampRgb(Eigen::Vector3d(r, g, b));
  };
  auto offWhite = [&](double lo, double hi) { return offWhiteOf(draw, lo, hi); };
  const Surface wall(offWhite(215, 245), roles.wall.color_class, roles.wall.object_type,
                     TruthKind::kWall);
  s.boxes.push_back(makeBox({0, hw + thick / 2}, {2 * (hl + thick), thick, wall_h}, 0, 0, wall));
  s.boxes.push_back(makeBox({0, -hw - thick / 2}, {2 * (hl + thick), thick, wall_h}, 0, 0, wall));
  const bool goals = o.goals && draw.chance(0.6);
  const double gap = std::min(hw, draw.uniform(0.3, 0.45));
  for (double side : {-1.0, 1.0}) {
    const double x = side * (hl + thick / 2);
    if (!goals) {
      s.boxes.push_back(makeBox({x, 0}, {thick, 2 * hw, wall_h}, 0, 0, wall));
      continue;
    }
    const double piece = hw - gap;
    s.boxes.push_back(makeBox({x, gap + piece / 2}, {thick, piece, wall_h}, 0, 0, wall));
    s.boxes.push_back(makeBox({x, -gap - piece / 2}, {thick, piece, wall_h}, 0, 0, wall));
    const SurfaceRole& g = side > 0 ? roles.cyan_goal : roles.yellow_goal;
    const Eigen::Vector3d rgb =
        side > 0 ? Eigen::Vector3d(52, 186, 208) : Eigen::Vector3d(232, 206, 44);
    s.boxes.push_back(
        makeBox({side * (hl + thick + 0.1), 0}, {0.2, 2 * gap, 0.3}, 0, 0,
                Surface(clampRgb(rgb * draw.uniform(0.85, 1.1)), g.color_class, g.object_type)));
  }
  addRandomLighting(s, draw.seed(), o);

  // Where the robot stands and looks, first: everything else keeps clear of it,
  // and half of what stands on the floor is placed in front of it.
  const double at_y = draw.uniform(-hw + 0.4, hw - 0.4), at_x = draw.uniform(-hl + 0.4, hl - 0.4);
  const Eigen::Vector2d at(at_x, at_y);
  const double yaw = std::atan2(-at.y(), -at.x()) + draw.uniform(-1.3, 1.3);
  const double start_yaw = wrapAngle(yaw);
  w.start = makePose(at.x(), at.y(), start_yaw);
  const double pan = degToRad(draw.uniform(-o.max_head_pan_deg, o.max_head_pan_deg));
  const double view = start_yaw + pan;  // where the camera looks
  std::vector<Eigen::Vector3d> placed{{at.x(), at.y(), 0.3}};
  auto freeSpot = [&](double radius, Eigen::Vector2d& p) {
    const bool ahead = objects.chance(0.5);
    for (int tries = 0; tries < 300; ++tries) {
      const double lx = hl - radius - 0.05, ly = hw - radius - 0.05;
      if (ahead && tries < 100) {
        const double r = objects.uniform(0.35, 2.5), a = view + objects.uniform(-0.5, 0.5);
        p = at + r * Eigen::Vector2d(std::cos(a), std::sin(a));
        if (std::abs(p.x()) > lx || std::abs(p.y()) > ly) continue;
      } else {
        p = {objects.uniform(-lx, lx), objects.uniform(-ly, ly)};
      }
      bool clear = true;
      for (const Eigen::Vector3d& q : placed)
        clear = clear && (p - q.head<2>()).norm() > radius + q.z() + 0.15;
      if (clear) {
        placed.emplace_back(p.x(), p.y(), radius);
        return true;
      }
    }
    return false;
  };

  // Mats of the other floor colours.
  const int mats = mat_draw.integer(0, o.max_mats);
  for (int i = 0; i < mats; ++i) {
    const double a = mat_draw.uniform(0.5, 1.6), b = mat_draw.uniform(0.4, 1.2);
    const double r = 0.5 * std::hypot(a, b);
    const Eigen::Vector2d c(mat_draw.uniform(-std::max(0.0, hl - r), std::max(0.0, hl - r)),
                            mat_draw.uniform(-std::max(0.0, hw - r), std::max(0.0, hw - r)));
    const std::size_t k = roles.floor_classes.size() > 1
                              ? 1 + static_cast<std::size_t>(i) % (roles.floor_classes.size() - 1)
                              : 0;
    FloorRegion m;
    m.polygon = rectangle(c, a, b, mat_draw.uniform(0, kPi));
    m.surface = Surface(clampRgb(matColours()[static_cast<std::size_t>(mat_draw.integer(0, 5))] *
                                 mat_draw.uniform(0.85, 1.15)),
                        roles.floor_classes[k], "");
    s.regions.push_back(m);
  }
  // White lines: one the camera looks along, a border line, the rest anywhere.
  const int lines = line_draw.integer(o.min_lines, std::max(o.min_lines, o.max_lines));
  int line_count = 0;
  for (int i = 0; i < lines; ++i) {
    Eigen::Vector2d p, d;
    double t0, t1;
    if (i == 0 && o.line_along_view) {
      const double a = view + line_draw.uniform(-0.15, 0.15);
      d = {std::cos(a), std::sin(a)};
      p = at + Eigen::Vector2d(-d.y(), d.x()) * line_draw.uniform(-0.08, 0.08);
      t0 = line_draw.uniform(-0.3, 0.4);
      t1 = t0 + line_draw.uniform(1.5, 4.0);
    } else if (i == 1 && o.border_lines) {
      const int side = line_draw.integer(0, 3);
      const double in = line_draw.uniform(0.1, 0.2);
      if (side < 2) {
        p = {0, (side == 0 ? 1 : -1) * (hw - in)};
        d = {1, 0};
        t0 = -hl + 0.1;
        t1 = hl - 0.1;
      } else {
        p = {(side == 2 ? 1 : -1) * (hl - in), 0};
        d = {0, 1};
        t0 = -hw + 0.1;
        t1 = hw - 0.1;
      }
    } else {
      const double a = line_draw.uniform(0, kPi);
      d = {std::cos(a), std::sin(a)};
      p = {line_draw.uniform(-hl, hl), line_draw.uniform(-hw, hw)};
      t0 = -line_draw.uniform(0.3, 1.5);
      t1 = line_draw.uniform(0.3, 1.5);
    }
    if (!clipToRect(p, d, hl - 0.02, hw - 0.02, t0, t1) || t1 - t0 < 0.2) continue;
    FloorRegion l;
    l.polygon = rectangle(p + 0.5 * (t0 + t1) * d, t1 - t0, line_draw.uniform(0.025, 0.05),
                          std::atan2(d.y(), d.x()));
    l.surface = Surface(offWhiteOf(line_draw, 222, 245), roles.line.color_class,
                        roles.line.object_type, TruthKind::kLine);
    s.regions.push_back(l);
    ++line_count;
  }
  // A centre circle: a line at every angle.
  if (o.ring_share > 0 && line_draw.chance(o.ring_share)) {
    FloorRegion ring;
    const double r = line_draw.uniform(0.3, 0.8), width = line_draw.uniform(0.025, 0.05);
    const Eigen::Vector2d c(line_draw.uniform(-0.3, 0.3) * std::max(0.0, hl - r),
                            line_draw.uniform(-0.3, 0.3) * std::max(0.0, hw - r));
    ring.ring = FloorRing{c, r - 0.5 * width, r + 0.5 * width};
    ring.surface = Surface(offWhiteOf(line_draw, 222, 245), roles.line.color_class,
                           roles.line.object_type, TruthKind::kLine);
    s.regions.push_back(ring);
    ++line_count;
  }
  // Tape of any colour.
  const int tapes = tape_draw.integer(0, o.max_tape);
  for (int i = 0; i < tapes; ++i) {
    const double a = tape_draw.uniform(0, kPi);
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    const double py = tape_draw.uniform(-hw, hw), px = tape_draw.uniform(-hl, hl);
    const Eigen::Vector2d p(px, py);
    double t0 = -tape_draw.uniform(0.15, 0.6), t1 = tape_draw.uniform(0.15, 0.6);
    if (!clipToRect(p, d, hl - 0.02, hw - 0.02, t0, t1) || t1 - t0 < 0.15) continue;
    FloorRegion t;
    t.polygon = rectangle(p + 0.5 * (t0 + t1) * d, t1 - t0, tape_draw.uniform(0.02, 0.05), a);
    const double tv = tape_draw.uniform(0.15, 0.95), ts = tape_draw.uniform(0.2, 1.0);
    t.surface = Surface(hsv(tape_draw.uniform(0, 360), ts, tv), roles.tape.color_class,
                        roles.tape.object_type, TruthKind::kTape);
    s.regions.push_back(t);
  }

  // Obstacles of every hue, some in the floor's, the walls' or the ball's colours.
  const int obstacles =
      objects.integer(o.min_obstacles, std::max(o.min_obstacles, o.max_obstacles));
  const Eigen::Vector3d easy_colours[] = {
      {120, 82, 52}, {110, 60, 140}, {60, 60, 66}, {150, 120, 100}};
  int obstacle_count = 0;
  for (int i = 0; i < obstacles; ++i) {
    const double shape = objects.uniform(0, 1);
    const double radius = shape < 0.5 ? 0.2 : 0.12;
    Eigen::Vector2d p;
    if (!freeSpot(radius, p)) continue;
    std::string cls = roles.obstacle.color_class;
    Eigen::Vector3d rgb;
    const double drawn = colours.uniform(0, 1);  // drawn either way: the rest stays as it was
    const double kind = o.hard_colours ? drawn : 1.0;
    if (kind < 0.2) {  // the floor's hue, darker or lighter
      rgb = s.floor.rgb *
            (colours.chance(0.5) ? colours.uniform(0.5, 0.75) : colours.uniform(1.25, 1.5));
    } else if (kind < 0.35) {  // white like a wall
      rgb = offWhiteOf(colours, 195, 240);
      cls = roles.wall.color_class;
    } else if (kind < 0.5) {  // orange like the ball
      rgb = {colours.uniform(220, 255), colours.uniform(95, 145), colours.uniform(15, 50)};
      cls = roles.ball.color_class;
    } else if (o.hard_colours) {
      const double v = colours.uniform(0.12, 0.9), sat = colours.uniform(0.15, 1.0);
      rgb = hsv(colours.uniform(0, 360), sat, v);
    } else {
      rgb = easy_colours[i % 4];
    }
    const Surface sf(clampRgb(rgb), cls, roles.obstacle.object_type, TruthKind::kObstacle);
    if (shape < 0.5) {
      const double sz = objects.uniform(0.05, 0.4), sy = objects.uniform(0.06, 0.35);
      const Eigen::Vector3d size(objects.uniform(0.06, 0.35), sy, sz);
      s.boxes.push_back(makeBox(p, size, objects.uniform(0, kPi), 0, sf));
    } else {
      Cylinder c;
      c.centre = p;
      const bool pole = shape > 0.85;
      c.radius = pole ? objects.uniform(0.01, 0.02) : objects.uniform(0.03, 0.1);
      c.height = pole ? objects.uniform(0.3, 0.8) : objects.uniform(0.1, 0.5);
      c.surface = sf;
      s.cylinders.push_back(c);
    }
    ++obstacle_count;
  }
  // Robots: a dark body under a coloured uniform.
  const int robots = objects.integer(0, o.max_robots);
  int robot_count = 0;
  for (int i = 0; i < robots; ++i) {
    Eigen::Vector2d p;
    if (!freeSpot(0.17, p)) continue;
    const bool red = objects.chance(0.5);
    const SurfaceRole& role = red ? roles.red_robot : roles.blue_robot;
    const Eigen::Vector3d uniform =
        red ? Eigen::Vector3d(200, 30, 40) : Eigen::Vector3d(40, 60, 180);
    const double robot_yaw = objects.uniform(0, kPi), dark = objects.uniform(35, 75);
    s.boxes.push_back(makeBox(p, {0.26, 0.14, 0.13}, robot_yaw, 0,
                              Surface({dark, dark, dark * 1.05}, roles.obstacle.color_class,
                                      role.object_type, TruthKind::kRobot)));
    s.boxes.push_back(makeBox(p, {0.22, 0.16, 0.08}, robot_yaw, 0.13,
                              Surface(clampRgb(uniform * objects.uniform(0.85, 1.15)),
                                      role.color_class, role.object_type, TruthKind::kRobot)));
    ++robot_count;
  }
  Eigen::Vector2d p;
  if (o.ball && objects.chance(0.6) && freeSpot(0.04, p)) {
    Sphere ball;
    ball.centre = {p.x(), p.y(), 0.04};
    ball.radius = 0.04;
    ball.surface = Surface(clampRgb(Eigen::Vector3d(250, 120, 30) * objects.uniform(0.85, 1.05)),
                           roles.ball.color_class, roles.ball.object_type, TruthKind::kBall);
    s.spheres.push_back(ball);
  }

  randomCamera(hs, mount, pan, camera_draw, o);
  SceneConditions& c = hs.conditions;
  c.mats = mats;
  c.lines = line_count;
  c.tape = tapes;
  c.obstacles = obstacle_count;
  c.robots = robot_count;
  return hs;
}

HardScene randomView(const World& world, const Eigen::Isometry3d& mount, unsigned seed,
                     const HardSceneOptions& o) {
  Draw draw(seed);
  HardScene hs;
  hs.world = world;
  addRandomLighting(hs.world.scene, draw.seed(), o);
  hs.world.start = randomPose(hs.world, draw, 0.25);
  randomCamera(hs, mount, degToRad(draw.uniform(-o.max_head_pan_deg, o.max_head_pan_deg)), draw, o);
  const Scene& s = hs.world.scene;
  hs.conditions.obstacles =
      static_cast<int>(s.boxes.size() + s.cylinders.size() + s.spheres.size());
  return hs;
}

void renderHardScene(const HardScene& hs, const CameraModel& model,
                     const std::vector<std::string>& class_names, std::vector<std::uint8_t>& rgb,
                     std::vector<std::uint8_t>& labels, SceneConditions* conditions) {
  const Eigen::Isometry3d world_T_camera = worldTRobot(hs.world.start) * hs.robot_T_camera;
  const Result<PlacedCamera> placed = PlacedCamera::create(model, world_T_camera);
  RenderOptions ro = hs.render;
  Renderer renderer(model);
  const FloorLighting lighting = FloorLighting::build(hs.world.scene, ro);
  if (!placed) {  // under the floor: nothing to see
    rgb.assign(static_cast<std::size_t>(model.width()) * model.height() * 3, 0);
    labels.assign(static_cast<std::size_t>(model.width()) * model.height(), 255);
    return;
  }
  if (hs.auto_exposure) {  // what the camera settles on, off by its lag
    RenderOptions probe = ro;
    probe.exposure = 1.0;
    probe.white_balance = {1, 1, 1};
    const CameraResponse camera =
        settledCamera(renderer, hs.world.scene, *placed, probe, &lighting);
    ro.exposure = camera.exposure() * hs.render.exposure;
    ro.white_balance = camera.whiteBalance().cwiseProduct(hs.render.white_balance);
  }
  renderer.render(hs.world.scene, *placed, ro, rgb, &labels, class_names, &lighting);
  if (conditions != nullptr) {
    *conditions = hs.conditions;
    const Lighting& l = hs.world.scene.lighting;
    conditions->brightness = l.brightness;
    conditions->ambient = l.ambient;
    conditions->light_temperatures_k.clear();
    for (const AreaLight& L : l.lights) conditions->light_temperatures_k.push_back(L.temperature_k);
    conditions->auto_exposure = hs.auto_exposure;
    conditions->exposure = ro.exposure;
    conditions->white_balance = ro.white_balance;
    conditions->noise_sigma = ro.noise_sigma;
  }
}

Result<SceneTruth> hardSceneTruth(const HardScene& hs, const CameraModel& model,
                                  const ScanOptions& scan) {
  Result<PlacedCamera> robot_cam = PlacedCamera::create(model, hs.robot_T_camera);
  if (!robot_cam) return Error{robot_cam.error()};
  ScanOptions far = scan;
  far.min_range_m = 0.0;
  far.max_range_m = 30.0;
  far.body_mask.clear();
  if (Status s = far.validate(); !s) return Error{s.error()};
  ImageLayout layout;
  layout.width = model.width();
  layout.height = model.height();
  layout.stride_bytes = 3 * static_cast<std::ptrdiff_t>(model.width());
  layout.format = PixelFormat::kYuv444;
  ScanGeometry geometry;
  if (Status s = computeScanGeometry(*robot_cam, far, layout, BodyMask{}, geometry); !s)
    return Error{s.error()};
  const Eigen::Vector3d cam = (worldTRobot(hs.world.start) * hs.robot_T_camera).translation();
  SceneTruth truth;
  for (const ScanRay& ray : geometry.rays()) {
    RayTruth rt;
    if (ray.in_view) {
      rt = rayTruth(hs.world.scene, cam, hs.world.start.translation(),
                    yawOf(hs.world.start) + ray.angle_rad, ray.near_m, ray.far_m);
    }
    rt.angle_rad = ray.angle_rad;
    truth.rays.push_back(std::move(rt));
  }
  return truth;
}

Result<ColorTable> trainOnHardScenes(const Config& config, unsigned seed, int scenes,
                                     const HardSceneOptions& options) {
  if (scenes < 1) return Error{"training needs at least one scene"};
  Result<SceneRoles> roles = SceneRoles::fromConfig(config);
  if (!roles) return Error{roles.error()};
  Result<CameraIntrinsics> intrinsics = toIntrinsics(config.camera.camera_info);
  if (!intrinsics) return Error{intrinsics.error()};
  Result<CameraModel> model = CameraModel::create(*intrinsics);
  if (!model) return Error{model.error()};
  Result<Eigen::Isometry3d> mount = poseFromXyzRpy(config.camera.pose.xyz, config.camera.pose.rpy);
  if (!mount) return Error{mount.error()};
  std::vector<std::string> names;
  for (const ColorClass& k : config.colors.classes) names.push_back(k.name);
  ColorExamples examples(static_cast<int>(names.size()));
  std::vector<std::uint8_t> rgb, labels;
  for (int i = 0; i < scenes; ++i) {
    const HardScene hs =
        randomHardScene(*roles, *mount, seed + 7919u * static_cast<unsigned>(i), options);
    renderHardScene(hs, *model, names, rgb, labels);
    if (Status s =
            internal::addRenderedExamples(examples, rgb, labels, model->width(), model->height());
        !s)
      return Error{s.error()};
  }
  return internal::trainForConfig(examples, config);
}

}  // namespace vsonar::sim
