#include "raycast.hpp"

#include <algorithm>
#include <cmath>

namespace vsonar::sim::internal {

bool InView::operator()(const Eigen::Vector3d& centre, double radius) const {
  const Eigen::Vector3d p = camera->opticalTRobot() * centre;
  if (p.z() < -radius) return false;
  const double nx = std::sqrt(1 + tan_x * tan_x), ny = std::sqrt(1 + tan_y * tan_y);
  return std::abs(p.x()) - tan_x * p.z() <= radius * nx &&
         std::abs(p.y()) - tan_y * p.z() <= radius * ny;
}

void Prepared::prepare(const Scene& sc, const InView* visible, const std::vector<int>* skip_boxes,
                       bool split) {
  scene = &sc;
  surfaces.clear();
  boxes.clear();
  cylinders.clear();
  spheres.clear();
  regions.clear();
  surfaces.push_back(&sc.floor);
  surfaces.push_back(&sc.outside);
  surfaces.push_back(&sc.sky);
  extent_is_box = false;
  if (sc.floor_extent.size() == 4) {
    extent_lo = extent_hi = sc.floor_extent.front();
    for (const Eigen::Vector2d& q : sc.floor_extent) {
      extent_lo = extent_lo.cwiseMin(q);
      extent_hi = extent_hi.cwiseMax(q);
    }
    // Every corner on the box's corners: the polygon is the box.
    extent_is_box = true;
    for (const Eigen::Vector2d& q : sc.floor_extent)
      extent_is_box = extent_is_box && (q.x() == extent_lo.x() || q.x() == extent_hi.x()) &&
                      (q.y() == extent_lo.y() || q.y() == extent_hi.y());
    extent_is_box = extent_is_box && extent_hi.x() > extent_lo.x() && extent_hi.y() > extent_lo.y();
  }
  auto material = [&](const Surface& s) {
    surfaces.push_back(&s);
    return static_cast<int>(surfaces.size()) - 1;
  };
  for (const FloorRegion& r : sc.regions) {
    PreparedRegion p;
    p.region = &r;
    if (r.ring) {
      p.lo = r.ring->centre - Eigen::Vector2d::Constant(r.ring->outer_m);
      p.hi = r.ring->centre + Eigen::Vector2d::Constant(r.ring->outer_m);
    } else {
      if (r.polygon.empty()) continue;
      p.lo = p.hi = r.polygon.front();
      for (const Eigen::Vector2d& q : r.polygon) {
        p.lo = p.lo.cwiseMin(q);
        p.hi = p.hi.cwiseMax(q);
      }
    }
    p.material = material(r.surface);
    regions.push_back(p);
  }
  for (const Cylinder& c : sc.cylinders) {
    const double r = std::hypot(c.radius, 0.5 * c.height);
    if (!visible || (*visible)({c.centre.x(), c.centre.y(), 0.5 * c.height}, r))
      cylinders.push_back({&c, material(c.surface)});
  }
  for (const Sphere& sp : sc.spheres) {
    if (!visible || (*visible)(sp.centre, sp.radius))
      spheres.push_back({&sp, material(sp.surface)});
  }
  for (std::size_t i = 0; i < sc.boxes.size(); ++i) {
    const Box& b = sc.boxes[i];
    if (skip_boxes &&
        std::find(skip_boxes->begin(), skip_boxes->end(), static_cast<int>(i)) != skip_boxes->end())
      continue;
    const PreparedBox whole = preparedBox(b);
    // Along its longer horizontal axis, in pieces of at most 0.5 m.
    const int axis = b.size.x() >= b.size.y() ? 0 : 1;
    const int pieces =
        split && b.size[axis] > 0.6 ? static_cast<int>(std::ceil(b.size[axis] / 0.5)) : 1;
    int mat = -1;
    for (int k = 0; k < pieces; ++k) {
      PreparedBox p = whole;
      if (pieces > 1) {
        p.half[axis] /= pieces;
        const double offset = (2 * k + 1 - pieces) * p.half[axis];
        const Eigen::Vector2d shift = axis == 0
                                          ? Eigen::Vector2d(whole.c * offset, whole.s * offset)
                                          : Eigen::Vector2d(-whole.s * offset, whole.c * offset);
        p.centre += Eigen::Vector3d(shift.x(), shift.y(), 0.0);
        p.r2 = p.half.squaredNorm();
        p.r = std::sqrt(p.r2);
      }
      p.box = static_cast<int>(i);
      if (visible && !(*visible)(p.centre, p.r)) continue;
      if (mat < 0) mat = material(b.surface);
      p.material = mat;
      boxes.push_back(p);
    }
  }
}

PreparedBox preparedBox(const Box& b) {
  PreparedBox p;
  p.centre = {b.centre.x(), b.centre.y(), b.z_min + 0.5 * b.size.z()};
  p.half = 0.5 * b.size;
  p.c = std::cos(b.yaw);
  p.s = std::sin(b.yaw);
  p.r2 = p.half.squaredNorm();
  p.r = std::sqrt(p.r2);
  return p;
}

// Slab test in the box's own frame.
bool hitBox(const PreparedBox& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max,
            double& t, Eigen::Vector3d& n) {
  const Eigen::Vector3d oc = b.centre - o;
  const double along = oc.dot(d), oc2 = oc.squaredNorm();
  if (along - b.r > t_max) return false;  // all of it beyond what is already hit
  if (oc2 - along * along > b.r2) return false;
  if (along < 0 && oc2 > b.r2) return false;  // behind the origin
  const double c = b.c, s = b.s;
  const Eigen::Vector3d q = -oc;
  const Eigen::Vector3d lo(c * q.x() + s * q.y(), -s * q.x() + c * q.y(), q.z());
  const Eigen::Vector3d ld(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
  double t0 = -kInf, t1 = kInf;
  int axis = -1;
  double sign = 0;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(ld[i]) < 1e-15) {
      if (std::abs(lo[i]) > b.half[i]) return false;
      continue;
    }
    double a = (-b.half[i] - lo[i]) / ld[i], bb = (b.half[i] - lo[i]) / ld[i];
    double sa = -1;
    if (a > bb) {
      std::swap(a, bb);
      sa = 1;
    }
    if (a > t0) {
      t0 = a;
      axis = i;
      sign = sa;
    }
    t1 = std::min(t1, bb);
  }
  if (t0 > t1 || t1 < 1e-9 || t0 < 1e-9 || axis < 0 || t0 >= t_max) return false;
  t = t0;
  Eigen::Vector3d ln = Eigen::Vector3d::Zero();
  ln[axis] = sign;
  n = Eigen::Vector3d(c * ln.x() - s * ln.y(), s * ln.x() + c * ln.y(), ln.z());
  return true;
}

bool hitCylinder(const Cylinder& cy, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                 double t_max, double& t, Eigen::Vector3d& n) {
  const double ox = o.x() - cy.centre.x(), oy = o.y() - cy.centre.y();
  // Beyond what is already hit: the horizontal distance to its axis, less the radius.
  if (-(ox * d.x() + oy * d.y()) - cy.radius > t_max) return false;
  double best = kInf;
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 1e-15) {
    const double b = 2 * (ox * d.x() + oy * d.y());
    const double cc = ox * ox + oy * oy - cy.radius * cy.radius;
    const double disc = b * b - 4 * a * cc;
    if (disc < 0) return false;  // the ray's line misses the infinite cylinder
    const double tt = (-b - std::sqrt(disc)) / (2 * a);
    const double z = o.z() + tt * d.z();
    if (tt > 1e-9 && z >= 0 && z <= cy.height) {
      best = tt;
      n = Eigen::Vector3d(ox + tt * d.x(), oy + tt * d.y(), 0).normalized();
    }
  }
  if (std::abs(d.z()) > 1e-15) {  // the top cap
    const double tt = (cy.height - o.z()) / d.z();
    const double x = ox + tt * d.x(), y = oy + tt * d.y();
    if (tt > 1e-9 && tt < best && x * x + y * y <= cy.radius * cy.radius) {
      best = tt;
      n = Eigen::Vector3d(0, 0, 1);
    }
  }
  if (best >= t_max) return false;
  t = best;
  return true;
}

bool hitSphere(const Sphere& sp, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double& t,
               Eigen::Vector3d& n) {
  const Eigen::Vector3d oc = o - sp.centre;
  const double b = oc.dot(d);
  const double c = oc.squaredNorm() - sp.radius * sp.radius;
  const double disc = b * b - c;
  if (disc < 0) return false;
  const double tt = -b - std::sqrt(disc);
  if (tt <= 1e-9) return false;
  t = tt;
  n = (oc + tt * d).normalized();
  return true;
}

int floorMaterial(const Prepared& p, const Eigen::Vector2d& q) {
  const Scene& scene = *p.scene;
  int m = kFloorMaterial;
  if (p.extent_is_box) {
    if (q.x() < p.extent_lo.x() || q.y() < p.extent_lo.y() || q.x() > p.extent_hi.x() ||
        q.y() > p.extent_hi.y())
      m = kOutsideMaterial;
  } else if (!scene.floor_extent.empty() && !insidePolygon(scene.floor_extent, q)) {
    m = kOutsideMaterial;
  }
  for (const PreparedRegion& r : p.regions) {
    if (q.x() < r.lo.x() || q.y() < r.lo.y() || q.x() > r.hi.x() || q.y() > r.hi.y()) continue;
    if (r.region->contains(q)) m = r.material;
  }
  return m;
}

PreparedHit castPrepared(const Prepared& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                         const ObjectSubset* subset) {
  PreparedHit hit;
  // The floor first: most rays end there, and nothing beyond it needs a test.
  const double tf = d.z() < 0 ? -o.z() / d.z() : kInf;
  const bool floor = tf > 0 && tf < kInf;
  double t_max = floor ? tf : kInf;
  double t = 0;
  Eigen::Vector3d n;
  auto box = [&](const PreparedBox& b) {
    if (hitBox(b, o, d, t_max, t, n)) {
      hit = {t, b.material, n, false};
      t_max = t;
    }
  };
  auto cylinder = [&](const PreparedCylinder& c) {
    if (hitCylinder(*c.cylinder, o, d, t_max, t, n)) {
      hit = {t, c.material, n, false};
      t_max = t;
    }
  };
  auto sphere = [&](const PreparedSphere& s) {
    if (hitSphere(*s.sphere, o, d, t, n) && t < t_max) {
      hit = {t, s.material, n, false};
      t_max = t;
    }
  };
  if (subset != nullptr) {
    for (std::uint16_t i : subset->boxes) box(p.boxes[i]);
    for (std::uint16_t i : subset->cylinders) cylinder(p.cylinders[i]);
    for (std::uint16_t i : subset->spheres) sphere(p.spheres[i]);
  } else {
    for (const PreparedBox& b : p.boxes) box(b);
    for (const PreparedCylinder& c : p.cylinders) cylinder(c);
    for (const PreparedSphere& s : p.spheres) sphere(s);
  }
  if (floor && tf <= t_max) {
    const Eigen::Vector2d q(o.x() + tf * d.x(), o.y() + tf * d.y());
    hit = {tf, floorMaterial(p, q), Eigen::Vector3d(0, 0, 1), true};
  }
  return hit;
}

bool blocked(const Prepared& p, const Eigen::Vector3d& from, const Eigen::Vector3d& d,
             double length) {
  double t = 0;
  Eigen::Vector3d n;
  for (const PreparedBox& b : p.boxes)
    if (hitBox(b, from, d, length, t, n)) return true;
  for (const PreparedCylinder& c : p.cylinders)
    if (hitCylinder(*c.cylinder, from, d, length, t, n)) return true;
  for (const PreparedSphere& s : p.spheres)
    if (hitSphere(*s.sphere, from, d, t, n) && t < length) return true;
  return false;
}

}  // namespace vsonar::sim::internal
