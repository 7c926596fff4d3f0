// The simulator's first piece: analytic scenes (a floor with coloured regions,
// boxes, cylinders and balls standing on it) rendered by casting one ray per
// pixel through the camera model, with exact ground truth: the class of every
// pixel and the true range of every object type along every ground ray.
//
// Depends on the core library only. Colours are RGB in 0..255.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vsonar/camera.hpp"
#include "vsonar/image.hpp"

namespace vsonar::sim {

struct Surface {
  Eigen::Vector3d rgb{128, 128, 128};
  std::string color_class;  // the colour class a labeller would give it
  std::string object_type;  // ground-truth object type ("" for the floor)
};

// A flat floor region (tape, a stripe, a rug): polygon in the robot frame.
struct FloorRegion {
  std::vector<Eigen::Vector2d> polygon;
  Surface surface;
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
  Eigen::Vector3d light_dir{0.5, 0.2, -0.85};  // from above, behind the robot
  // Lighting varies over the floor: brightness × (1 − falloff · d²), d the
  // distance (m) from the floor point under the lamp.
  Eigen::Vector2d lamp_xy{0, 0};
  double lamp_falloff = 0.03;
};

// Whether p lies inside the polygon (even-odd rule).
bool insidePolygon(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p);

struct Hit {
  double t = 0.0;  // distance along the (unit) ray
  const Surface* surface = nullptr;
  Eigen::Vector3d normal{0, 0, 1};
  bool is_floor = false;
};

// Nearest surface along origin + t dir (dir unit length, robot frame), or the sky.
Hit castRay(const Scene& scene, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir);

struct RenderOptions {
  double noise_sigma = 2.0;  // sensor noise per channel (0..255 units)
  unsigned seed = 1;
  double ambient = 0.55;  // shading: ambient + diffuse · max(0, n·(-light))
  double diffuse = 0.45;
};

// RGB (r, g, b bytes per pixel, rows without padding) and, if `labels` is not
// null, the colour class of every pixel (an index into `class_names`, 255 when
// the surface's class is not among them).
void renderRgb(const Scene& scene, const PlacedCamera& camera, const RenderOptions& options,
               std::vector<std::uint8_t>& rgb, std::vector<std::uint8_t>* labels = nullptr,
               const std::vector<std::string>& class_names = {});

// Renders frames of one camera model: each pixel's ray (through the model's
// distortion, so frames are distorted as the model says) is found once.
class Renderer {
 public:
  explicit Renderer(const CameraModel& model);
  // As renderRgb; `camera` must use a model of the same size.
  void render(const Scene& scene, const PlacedCamera& camera, const RenderOptions& options,
              std::vector<std::uint8_t>& rgb, std::vector<std::uint8_t>* labels = nullptr,
              const std::vector<std::string>& class_names = {});

 private:
  int width_ = 0, height_ = 0;
  std::vector<Eigen::Vector3d> rays_;  // unit, optical frame; zero where the model has none
  double tan_x_ = 0, tan_y_ = 0;       // the widest |x/z|, |y/z| of any ray: the view's pyramid
};

// RGB → YUYV with vsonar::rgbToYuv (chroma averaged over each pixel pair).
std::vector<std::uint8_t> rgbToYuyv(const std::vector<std::uint8_t>& rgb, int width, int height);
void rgbToYuyv(const std::vector<std::uint8_t>& rgb, int width, int height,
               std::vector<std::uint8_t>& out);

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

}  // namespace vsonar::sim
