#include "vsonar/sim/scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace vsonar::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool insidePolygon(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      in = !in;
    }
  }
  return in;
}

// Slab test in the box's own frame.
bool hitBox(const Box& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double& t,
            Eigen::Vector3d& n) {
  // Most rays miss most boxes: reject by the bounding sphere before any trigonometry.
  const Eigen::Vector3d centre(b.centre.x(), b.centre.y(), b.z_min + 0.5 * b.size.z());
  const Eigen::Vector3d oc = centre - o;
  const double along = oc.dot(d), r2 = 0.25 * b.size.squaredNorm();
  if (oc.squaredNorm() - along * along > r2) return false;
  if (along < 0 && oc.squaredNorm() > r2) return false;  // behind the origin
  const double c = std::cos(b.yaw), s = std::sin(b.yaw);
  auto toLocal = [&](const Eigen::Vector3d& v, bool point) {
    const Eigen::Vector3d q = point ? Eigen::Vector3d(v.x() - b.centre.x(), v.y() - b.centre.y(),
                                                      v.z() - b.z_min - 0.5 * b.size.z())
                                    : v;
    return Eigen::Vector3d(c * q.x() + s * q.y(), -s * q.x() + c * q.y(), q.z());
  };
  const Eigen::Vector3d lo = toLocal(o, true), ld = toLocal(d, false);
  const Eigen::Vector3d half = 0.5 * b.size;
  double t0 = -kInf, t1 = kInf;
  int axis = -1;
  double sign = 0;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(ld[i]) < 1e-15) {
      if (std::abs(lo[i]) > half[i]) return false;
      continue;
    }
    double a = (-half[i] - lo[i]) / ld[i], bb = (half[i] - lo[i]) / ld[i];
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
  if (t0 > t1 || t1 < 1e-9 || t0 < 1e-9 || axis < 0) return false;
  t = t0;
  Eigen::Vector3d ln = Eigen::Vector3d::Zero();
  ln[axis] = sign;
  n = Eigen::Vector3d(c * ln.x() - s * ln.y(), s * ln.x() + c * ln.y(), ln.z());
  return true;
}

bool hitCylinder(const Cylinder& cy, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double& t,
                 Eigen::Vector3d& n) {
  const double ox = o.x() - cy.centre.x(), oy = o.y() - cy.centre.y();
  double best = kInf;
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 1e-15) {
    const double b = 2 * (ox * d.x() + oy * d.y());
    const double cc = ox * ox + oy * oy - cy.radius * cy.radius;
    const double disc = b * b - 4 * a * cc;
    if (disc >= 0) {
      const double tt = (-b - std::sqrt(disc)) / (2 * a);
      const double z = o.z() + tt * d.z();
      if (tt > 1e-9 && z >= 0 && z <= cy.height) {
        best = tt;
        n = Eigen::Vector3d(ox + tt * d.x(), oy + tt * d.y(), 0).normalized();
      }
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
  if (best == kInf) return false;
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

}  // namespace

Hit castRay(const Scene& scene, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  Hit hit;
  hit.t = kInf;
  hit.surface = &scene.sky;
  double t = 0;
  Eigen::Vector3d n;
  for (const Box& b : scene.boxes) {
    if (hitBox(b, o, d, t, n) && t < hit.t) hit = {t, &b.surface, n, false};
  }
  for (const Cylinder& c : scene.cylinders) {
    if (hitCylinder(c, o, d, t, n) && t < hit.t) hit = {t, &c.surface, n, false};
  }
  for (const Sphere& s : scene.spheres) {
    if (hitSphere(s, o, d, t, n) && t < hit.t) hit = {t, &s.surface, n, false};
  }
  if (d.z() < 0) {
    const double tf = -o.z() / d.z();
    if (tf > 0 && tf < hit.t) {
      const Eigen::Vector2d p(o.x() + tf * d.x(), o.y() + tf * d.y());
      const Surface* s = &scene.floor;
      if (!scene.floor_extent.empty() && !insidePolygon(scene.floor_extent, p)) s = &scene.outside;
      for (const FloorRegion& r : scene.regions) {
        if (insidePolygon(r.polygon, p)) s = &r.surface;
      }
      hit = {tf, s, Eigen::Vector3d(0, 0, 1), true};
    }
  }
  return hit;
}

void renderRgb(const Scene& scene, const PlacedCamera& camera, const RenderOptions& options,
               std::vector<std::uint8_t>& rgb, std::vector<std::uint8_t>* labels,
               const std::vector<std::string>& class_names) {
  const int w = camera.model().width(), h = camera.model().height();
  rgb.assign(static_cast<std::size_t>(w) * h * 3, 0);
  if (labels != nullptr) labels->assign(static_cast<std::size_t>(w) * h, 255);
  std::mt19937 rng(options.seed);
  std::normal_distribution<double> noise(0.0, options.noise_sigma);
  const Eigen::Vector3d light = -scene.light_dir.normalized();
  const Eigen::Vector3d origin = camera.position();
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const std::optional<Eigen::Vector3d> ray = camera.model().pixelToRay({u, v});
      Eigen::Vector3d colour = scene.sky.rgb;
      const Surface* surface = &scene.sky;
      if (ray) {
        const Eigen::Vector3d d = (camera.robotTOptical().linear() * *ray).normalized();
        const Hit hit = castRay(scene, origin, d);
        surface = hit.surface;
        double shade = 1.0;
        if (hit.surface != &scene.sky) {
          shade = options.ambient + options.diffuse * std::max(0.0, hit.normal.dot(light));
          if (hit.is_floor) shade = std::min(1.0, shade + 0.05 * std::sin(3.0 * d.x()));
        }
        colour = surface->rgb * shade;
      }
      for (int c = 0; c < 3; ++c) {
        rgb[3 * i + c] = static_cast<std::uint8_t>(std::clamp(colour[c] + noise(rng), 0.0, 255.0));
      }
      if (labels != nullptr) {
        const auto it = std::find(class_names.begin(), class_names.end(), surface->color_class);
        if (it != class_names.end())
          (*labels)[i] = static_cast<std::uint8_t>(it - class_names.begin());
      }
    }
  }
}

std::vector<std::uint8_t> rgbToYuyv(const std::vector<std::uint8_t>& rgb, int width, int height) {
  std::vector<std::uint8_t> out(static_cast<std::size_t>(width) * height * 2);
  for (std::size_t p = 0; p + 1 < static_cast<std::size_t>(width) * height; p += 2) {
    const Yuv a = rgbToYuv(rgb[3 * p], rgb[3 * p + 1], rgb[3 * p + 2]);
    const Yuv b = rgbToYuv(rgb[3 * p + 3], rgb[3 * p + 4], rgb[3 * p + 5]);
    out[2 * p] = a.y;
    out[2 * p + 1] = static_cast<std::uint8_t>((a.u + b.u + 1) / 2);
    out[2 * p + 2] = b.y;
    out[2 * p + 3] = static_cast<std::uint8_t>((a.v + b.v + 1) / 2);
  }
  return out;
}

std::optional<double> trueRange(const Scene& scene, const Eigen::Vector3d& cam, double angle_rad,
                                const std::string& type, double max_range_m) {
  return trueRangeFrom(scene, cam, Eigen::Vector2d::Zero(), angle_rad, type, max_range_m);
}

std::optional<double> trueRangeFrom(const Scene& scene, const Eigen::Vector3d& cam,
                                    const Eigen::Vector2d& origin, double angle_rad,
                                    const std::string& type, double max_range_m) {
  const Eigen::Vector2d dir(std::cos(angle_rad), std::sin(angle_rad));
  // Which surface hides floor point P(s) from the camera (nullptr: none).
  auto hider = [&](double s) -> const Surface* {
    const Eigen::Vector3d p(origin.x() + s * dir.x(), origin.y() + s * dir.y(), 0.0);
    const Eigen::Vector3d seg = p - cam;
    const double len = seg.norm();
    const Hit hit = castRay(scene, cam, seg / len);
    if (hit.is_floor || hit.t >= len - 1e-9) {
      // The floor point itself is reached; outside the floor's extent counts as an obstacle.
      if (hit.is_floor && hit.surface == &scene.outside) return &scene.outside;
      return nullptr;
    }
    return hit.surface;
  };
  // March to the first floor point that `type` hides, then bisect its start.
  auto hiddenByType = [&](double s) {
    const Surface* h = hider(s);
    return h != nullptr && h->object_type == type;
  };
  constexpr double kStep = 0.004;
  for (double s = kStep; s <= max_range_m; s += kStep) {
    if (!hiddenByType(s)) continue;
    double a = s - kStep, b = s;
    for (int it = 0; it < 40; ++it) {
      const double m = 0.5 * (a + b);
      (hiddenByType(m) ? b : a) = m;
    }
    return b;
  }
  return std::nullopt;
}

}  // namespace vsonar::sim
