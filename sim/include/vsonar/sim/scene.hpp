// The simulator's scenes: a floor with coloured regions (mats, lines, tape),
// boxes, cylinders and balls standing on it, the lights of the room, and exact
// ground truth: which surface every ray meets and the true range of every
// object type along every ground ray. render.hpp draws them.
//
// Depends on the core library only. Colours are RGB in 0..255.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vsonar/camera.hpp"
#include "vsonar/evaluation.hpp"
#include "vsonar/image.hpp"

namespace vsonar::sim {

struct Surface {
  Surface() = default;
  Surface(Eigen::Vector3d rgb_, std::string color_class_, std::string object_type_,
          std::optional<TruthKind> kind_ = std::nullopt)
      : rgb(std::move(rgb_)),
        color_class(std::move(color_class_)),
        object_type(std::move(object_type_)),
        kind(kind_) {}

  Eigen::Vector3d rgb{128, 128, 128};  // its colour under white light of intensity 1
  std::string color_class;             // the colour class a labeller would give it
  std::string object_type;             // ground-truth object type ("" for the floor)
  // What it is for the truth of `vsonar dataset` (wall, obstacle, robot, ball,
  // tape, line); unset: what the object type's name suggests (truthKindOfType).
  std::optional<TruthKind> kind;
};

// The kind of a surface that is an object (object_type not empty).
TruthKind kindOf(const Surface& surface);

// A flat floor region (tape, a stripe, a rug): polygon in the robot frame.
// A ring on the floor (a centre circle): inner_m <= |p - centre| <= outer_m.
struct FloorRing {
  Eigen::Vector2d centre{0, 0};
  double inner_m = 0.7;
  double outer_m = 0.75;
};

struct FloorRegion {
  std::vector<Eigen::Vector2d> polygon;  // its outline (even-odd rule); unused for a ring
  std::optional<FloorRing> ring;         // set: the region is this ring instead
  Surface surface;
  bool contains(const Eigen::Vector2d& p) const;
};

// A box standing on the floor: centre (x, y), size (length along its own x,
// width, height), rotated by yaw about z. `z_min` > 0 lifts it (a table top).
struct Box {
  Eigen::Vector2d centre{0, 0};
  Eigen::Vector3d size{0.1, 0.1, 0.1};
  double yaw = 0.0;
  double z_min = 0.0;
  Surface surface;
};

struct Cylinder {
  Eigen::Vector2d centre{0, 0};
  double radius = 0.05;
  double height = 0.2;
  Surface surface;
};

struct Sphere {
  Eigen::Vector3d centre{0, 0, 0.04};
  double radius = 0.04;
  Surface surface;
};

// An area light: a horizontal disc facing down (a ceiling lamp, a window's
// patch of sky) whose light falls off as a Lambertian emitter's. Scene frame, m.
struct AreaLight {
  Eigen::Vector3d centre{0, 0, 2.5};
  double radius_m = 0.3;
  // Irradiance on the floor right under it (1: a white surface shows its rgb).
  double intensity = 0.8;
  // Samples of it for soft shadows; 0: RenderOptions::shadow_samples (a small,
  // far light such as the sun needs few: its shadows are sharp).
  int shadow_samples = 0;
  // The share of it that lights objects, which are not shadowed: 1 for a lamp,
  // the open share of the window for the sun shining through one.
  double object_share = 1.0;
  // Its colour, linear RGB of luminance 1: lightColour(temperature_k), which
  // is what the simulator's random lights set; temperature_k says what it was.
  Eigen::Vector3d rgb{1, 1, 1};
  double temperature_k = 6500.0;
};

// How the scene is lit. With area lights, the floor takes their light (and,
// rendered with shadows, their soft cast shadows) plus the ambient light;
// without, the plain model of the first simulator: one directional light and a
// lamp's fall-off (Scene::light_dir, lamp_xy, lamp_falloff).
struct Lighting {
  std::vector<AreaLight> lights;
  double ambient = 0.25;  // light from everywhere (the room's bounce), linear
  Eigen::Vector3d ambient_rgb{1, 1, 1};
  double brightness = 1.0;  // scales all of it: the scene's light level
};

// The floor's own texture: its albedo times 1 + fine · n(p / fine_cell_m) +
// patches · n(p / patch_cell_m), n smooth value noise in [-1, 1] (carpet grain,
// worn and darker patches). 0 amplitudes: a flat colour.
struct FloorTexture {
  double fine = 0.0;
  double fine_cell_m = 0.015;
  double patches = 0.0;
  double patch_cell_m = 0.45;
  unsigned seed = 1;
};

struct Scene {
  Surface floor{{60, 140, 70}, "floor_green", ""};
  // Floor outside `floor_extent` (a polygon; empty = infinite floor).
  std::vector<Eigen::Vector2d> floor_extent;
  Surface outside{{150, 140, 130}, "unknown", "unknown_obstacle"};
  Surface sky{{150, 110, 170}, "unknown", ""};  // the room above the floor
  std::vector<FloorRegion> regions;
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
  std::vector<Sphere> spheres;
  // Boxes that shadow the floor but are never seen: a window's wall and frame
  // between the sun and the room (the light falls in as bright patches).
  std::vector<Box> shadow_casters;
  Lighting lighting;
  FloorTexture floor_texture;
  // The plain model (no area lights): a directional light,
  Eigen::Vector3d light_dir{0.5, 0.2, -0.85};  // from above, behind the robot
  // Lighting varies over the floor: brightness × (1 − falloff · d²), d the
  // distance (m) from the floor point under the lamp.
  Eigen::Vector2d lamp_xy{0, 0};
  double lamp_falloff = 0.03;
};

// Whether p lies inside the polygon or on its border (vertices in either
// order, the last not repeated; Boost.Geometry's covered_by).
bool insidePolygon(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p);
// The polygon's area (m², whichever the vertices' order; Boost.Geometry).
double polygonArea(const std::vector<Eigen::Vector2d>& polygon);

struct Hit {
  double t = 0.0;  // distance along the (unit) ray
  const Surface* surface = nullptr;
  Eigen::Vector3d normal{0, 0, 1};
  bool is_floor = false;
};

// Nearest surface along origin + t dir (dir unit length, robot frame), or the sky.
Hit castRay(const Scene& scene, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir);

// True range along the ground ray at `angle_rad` of the first floor point whose
// line of sight from the camera is blocked first by a surface whose object_type
// is `type`, searched up to `max_range_m`: the occlusion boundary, what visual
// sonar measures. nullopt when there is none. Floor outside the floor's extent
// counts as hidden by `outside`.
std::optional<double> trueRange(const Scene& scene, const Eigen::Vector3d& camera_position,
                                double angle_rad, const std::string& type, double max_range_m);

// The same for a robot standing at `origin` of the scene's floor: the ground ray
// starts there, `angle_rad` in the scene's frame (the robot's yaw + the ray's angle).
std::optional<double> trueRangeFrom(const Scene& scene, const Eigen::Vector3d& camera_position,
                                    const Eigen::Vector2d& origin, double angle_rad,
                                    const std::string& type, double max_range_m);

// The exact truth of one ground ray from `origin` at `angle_rad` (scene frame),
// seen from `camera_position`, over [start_m, end_m] (the ray's part in the
// image): per object type its first floor point that the camera cannot see as
// free floor (hidden by a solid of that type, or covered by a flat region of
// it: tape, a line), found by marching (4 mm steps near the robot, growing to
// 0.5 % of the range) and bisection to 0.1 mm. `visible_end_m` stops at the
// first solid; objects beyond it are listed when their boundary is in sight
// (a wall behind a low box), with seen = false when it is not. The floor
// outside the scene's floor extent counts as the `outside` surface.
RayTruth rayTruth(const Scene& scene, const Eigen::Vector3d& camera_position,
                  const Eigen::Vector2d& origin, double angle_rad, double start_m, double end_m);

}  // namespace vsonar::sim
