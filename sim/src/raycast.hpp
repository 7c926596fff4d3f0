// Ray casting through a Scene prepared for many rays: each box's rotation and
// bounding sphere found once, every surface numbered (its "material"), objects
// out of a camera's view skipped. Shared by the renderer, the light map and the
// truth (never installed).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <vector>

#include "vsonar/camera.hpp"
#include "vsonar/sim/scene.hpp"

namespace vsonar::sim::internal {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct PreparedBox {
  Eigen::Vector3d centre;  // of the box's volume
  Eigen::Vector3d half;
  double c = 1, s = 0;   // cos, sin of its yaw
  double r = 0, r2 = 0;  // bounding radius, squared
  int material = 0;
  int box = -1;  // its index in scene.boxes
};

struct PreparedCylinder {
  const Cylinder* cylinder = nullptr;
  int material = 0;
};

struct PreparedSphere {
  const Sphere* sphere = nullptr;
  int material = 0;
};

struct PreparedRegion {
  const FloorRegion* region = nullptr;
  Eigen::Vector2d lo, hi;  // its bounding box
  int material = 0;
};

// Whether a bounding sphere can be in a camera's view: the pyramid
// |x| <= tan_x z, |y| <= tan_y z of the optical frame that holds every pixel's ray.
struct InView {
  const PlacedCamera* camera;
  double tan_x, tan_y;
  bool operator()(const Eigen::Vector3d& centre, double radius) const;
};

// Materials: 0 the floor, 1 outside the floor's extent, 2 the sky, then the
// regions and the objects that were prepared, in that order.
constexpr int kFloorMaterial = 0, kOutsideMaterial = 1, kSkyMaterial = 2;

struct Prepared {
  const Scene* scene = nullptr;
  std::vector<const Surface*> surfaces;  // by material
  std::vector<PreparedBox> boxes;
  std::vector<PreparedCylinder> cylinders;
  std::vector<PreparedSphere> spheres;
  std::vector<PreparedRegion> regions;
  // The floor's extent as a box when it is one (axis-aligned rectangle): a
  // cheaper test than the polygon's.
  bool extent_is_box = false;
  Eigen::Vector2d extent_lo{0, 0}, extent_hi{0, 0};

  // Every object, or (`visible` given) only those the camera can see; boxes
  // whose index is in `skip_boxes` are left out (the movers, for the light map).
  // With `split`, boxes longer than 0.6 m (walls) are cut into pieces of at
  // most 0.5 m, the same solid: small bounding spheres for per-tile culling and
  // shadow footprints (a plain cast of every object is faster without).
  void prepare(const Scene& sc, const InView* visible = nullptr,
               const std::vector<int>* skip_boxes = nullptr, bool split = false);
};

// Some of the prepared objects (indices into Prepared's lists): those a tile of
// pixels can see.
struct ObjectSubset {
  std::vector<std::uint16_t> boxes, cylinders, spheres;
  void clear() {
    boxes.clear();
    cylinders.clear();
    spheres.clear();
  }
};

struct PreparedHit {
  double t = kInf;  // distance along the (unit) ray
  int material = kSkyMaterial;
  Eigen::Vector3d normal{0, 0, 1};
  bool is_floor = false;
};

// A box prepared for ray tests: its volume's centre, half sizes, yaw's cos and
// sin and bounding sphere (material and index left to the caller).
PreparedBox preparedBox(const Box& b);

// Only hits nearer than `t_max` count.
bool hitBox(const PreparedBox& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max,
            double& t, Eigen::Vector3d& n);
bool hitCylinder(const Cylinder& cy, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                 double t_max, double& t, Eigen::Vector3d& n);
bool hitSphere(const Sphere& sp, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double& t,
               Eigen::Vector3d& n);

// The floor's material at floor point q: a region (the last that holds it
// wins), outside the extent, or the floor.
int floorMaterial(const Prepared& p, const Eigen::Vector2d& q);

// Nearest surface along o + t d (d unit length), among every prepared object or
// (`subset`) only those.
PreparedHit castPrepared(const Prepared& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                         const ObjectSubset* subset = nullptr);

// Whether anything prepared blocks the segment from `from` towards unit `d`
// before distance `length` (shadow rays).
bool blocked(const Prepared& p, const Eigen::Vector3d& from, const Eigen::Vector3d& d,
             double length);

}  // namespace vsonar::sim::internal
