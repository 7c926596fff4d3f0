#include "vsonar/sim/scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

namespace vsonar::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The scene prepared for many rays: each box's rotation and bounding sphere
// found once (most rays miss most boxes, and walls are long).
struct PreparedBox {
  Eigen::Vector3d centre;  // of the box's volume
  Eigen::Vector3d half;
  double c = 1, s = 0;   // cos, sin of its yaw
  double r = 0, r2 = 0;  // bounding radius, squared
  const Surface* surface = nullptr;
};

// Whether a bounding sphere can be in a camera's view: the pyramid
// |x| <= tan_x z, |y| <= tan_y z of the optical frame that holds every pixel's ray.
struct InView {
  const PlacedCamera* camera;
  double tan_x, tan_y;
  bool operator()(const Eigen::Vector3d& centre, double radius) const {
    const Eigen::Vector3d p = camera->opticalTRobot() * centre;
    if (p.z() < -radius) return false;
    const double nx = std::sqrt(1 + tan_x * tan_x), ny = std::sqrt(1 + tan_y * tan_y);
    return std::abs(p.x()) - tan_x * p.z() <= radius * nx &&
           std::abs(p.y()) - tan_y * p.z() <= radius * ny;
  }
};

struct Prepared {
  const Scene* scene = nullptr;
  std::vector<PreparedBox> boxes;
  std::vector<const Cylinder*> cylinders;
  std::vector<const Sphere*> spheres;

  // Every object, or (`visible` given) only those the camera can see.
  void prepare(const Scene& sc, const InView* visible = nullptr) {
    scene = &sc;
    boxes.clear();
    cylinders.clear();
    spheres.clear();
    for (const Cylinder& c : sc.cylinders) {
      const double r = std::hypot(c.radius, 0.5 * c.height);
      if (!visible || (*visible)({c.centre.x(), c.centre.y(), 0.5 * c.height}, r))
        cylinders.push_back(&c);
    }
    for (const Sphere& sp : sc.spheres) {
      if (!visible || (*visible)(sp.centre, sp.radius)) spheres.push_back(&sp);
    }
    for (const Box& b : sc.boxes) {
      PreparedBox p;
      p.centre = {b.centre.x(), b.centre.y(), b.z_min + 0.5 * b.size.z()};
      p.half = 0.5 * b.size;
      p.c = std::cos(b.yaw);
      p.s = std::sin(b.yaw);
      p.r2 = p.half.squaredNorm();
      p.r = std::sqrt(p.r2);
      p.surface = &b.surface;
      if (!visible || (*visible)(p.centre, p.r)) boxes.push_back(p);
    }
  }
};

// Slab test in the box's own frame.
// Only hits nearer than `t_max` count.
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

Hit castPrepared(const Prepared& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const Scene& scene = *p.scene;
  Hit hit;
  hit.t = kInf;
  hit.surface = &scene.sky;
  // The floor first: most rays end there, and nothing beyond it needs a test.
  const double tf = d.z() < 0 ? -o.z() / d.z() : kInf;
  const bool floor = tf > 0 && tf < kInf;
  double t_max = floor ? tf : kInf;
  double t = 0;
  Eigen::Vector3d n;
  for (const PreparedBox& b : p.boxes) {
    if (hitBox(b, o, d, t_max, t, n)) {
      hit = {t, b.surface, n, false};
      t_max = t;
    }
  }
  for (const Cylinder* c : p.cylinders) {
    if (hitCylinder(*c, o, d, t_max, t, n)) {
      hit = {t, &c->surface, n, false};
      t_max = t;
    }
  }
  for (const Sphere* s : p.spheres) {
    if (hitSphere(*s, o, d, t, n) && t < t_max) {
      hit = {t, &s->surface, n, false};
      t_max = t;
    }
  }
  if (floor && tf <= t_max) {
    const Eigen::Vector2d q(o.x() + tf * d.x(), o.y() + tf * d.y());
    const Surface* s = &scene.floor;
    if (!scene.floor_extent.empty() && !insidePolygon(scene.floor_extent, q)) s = &scene.outside;
    for (const FloorRegion& r : scene.regions) {
      if (insidePolygon(r.polygon, q)) s = &r.surface;
    }
    hit = {tf, s, Eigen::Vector3d(0, 0, 1), true};
  }
  return hit;
}

// N(0, 1) samples, drawn once: the sensor noise of a pixel channel is one of
// them picked by a fast hash, so a frame's noise costs a few instructions.
const std::array<float, 1024>& gaussianTable() {
  static const std::array<float, 1024> table = [] {
    std::array<float, 1024> t{};
    std::mt19937 rng(12345);
    std::normal_distribution<float> n(0.0f, 1.0f);
    for (float& v : t) v = n(rng);
    return t;
  }();
  return table;
}

}  // namespace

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

Hit castRay(const Scene& scene, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  Prepared p;
  p.prepare(scene);
  return castPrepared(p, o, d);
}

Renderer::Renderer(const CameraModel& model) : width_(model.width()), height_(model.height()) {
  rays_.resize(static_cast<std::size_t>(width_) * height_);
  for (int v = 0; v < height_; ++v) {
    for (int u = 0; u < width_; ++u) {
      const std::optional<Eigen::Vector3d> ray = model.pixelToRay({u, v});
      rays_[static_cast<std::size_t>(v) * width_ + u] =
          ray ? ray->normalized() : Eigen::Vector3d(0, 0, 0);
      if (ray && ray->z() > 0) {
        tan_x_ = std::max(tan_x_, std::abs(ray->x() / ray->z()));
        tan_y_ = std::max(tan_y_, std::abs(ray->y() / ray->z()));
      }
    }
  }
}

void Renderer::render(const Scene& scene, const PlacedCamera& camera, const RenderOptions& options,
                      std::vector<std::uint8_t>& rgb, std::vector<std::uint8_t>* labels,
                      const std::vector<std::string>& class_names) {
  const int w = width_, h = height_;
  rgb.resize(static_cast<std::size_t>(w) * h * 3);
  if (labels != nullptr) labels->assign(static_cast<std::size_t>(w) * h, 255);
  thread_local Prepared prepared;
  const InView in_view{&camera, tan_x_, tan_y_};
  prepared.prepare(scene, &in_view);
  // The label of each surface, found once (not a string search per pixel).
  std::vector<std::pair<const Surface*, std::uint8_t>> label_of;
  auto labelOf = [&](const Surface* s) -> std::uint8_t {
    for (const auto& [surface, label] : label_of)
      if (surface == s) return label;
    const auto it = std::find(class_names.begin(), class_names.end(), s->color_class);
    const std::uint8_t label =
        it == class_names.end() ? 255 : static_cast<std::uint8_t>(it - class_names.begin());
    label_of.emplace_back(s, label);
    return label;
  };
  const std::array<float, 1024>& gauss = gaussianTable();
  const float sigma = static_cast<float>(options.noise_sigma);
  std::uint32_t state = options.seed * 2654435761u + 0x9e3779b9u;
  if (state == 0) state = 1;
  const Eigen::Vector3d light = -scene.light_dir.normalized();
  const Eigen::Vector3d origin = camera.position();
  const Eigen::Matrix3d R = camera.robotTOptical().linear();
  const Eigen::Vector2d lamp = scene.lamp_xy;
  for (std::size_t i = 0; i < rays_.size(); ++i) {
    const Eigen::Vector3d& ray = rays_[i];
    Eigen::Vector3d colour = scene.sky.rgb;
    const Surface* surface = &scene.sky;
    if (ray.z() > 0) {
      const Eigen::Vector3d d = R * ray;
      const Hit hit = castPrepared(prepared, origin, d);
      surface = hit.surface;
      double shade = 1.0;
      if (hit.surface != &scene.sky) {
        shade = options.ambient + options.diffuse * std::max(0.0, hit.normal.dot(light));
        // The room's lamp: light falls off with the squared distance from
        // the point under it (world frame), so the floor is not one colour.
        const Eigen::Vector2d at = (origin + hit.t * d).head<2>() - lamp;
        shade *= std::max(0.0, 1.0 - scene.lamp_falloff * at.squaredNorm());
      }
      colour = surface->rgb * shade;
    }
    // xorshift32: 30 bits, 10 per channel.
    state ^= state << 13;
    state ^= state >> 17;
    state ^= state << 5;
    for (int c = 0; c < 3; ++c) {
      const float noise = sigma * gauss[(state >> (10 * c)) & 1023u];
      rgb[3 * i + c] = static_cast<std::uint8_t>(
          std::clamp(static_cast<float>(colour[c]) + noise + 0.5f, 0.0f, 255.0f));
    }
    if (labels != nullptr) (*labels)[i] = labelOf(surface);
  }
}

void renderRgb(const Scene& scene, const PlacedCamera& camera, const RenderOptions& options,
               std::vector<std::uint8_t>& rgb, std::vector<std::uint8_t>* labels,
               const std::vector<std::string>& class_names) {
  Renderer(camera.model()).render(scene, camera, options, rgb, labels, class_names);
}

std::vector<std::uint8_t> rgbToYuyv(const std::vector<std::uint8_t>& rgb, int width, int height) {
  std::vector<std::uint8_t> out;
  rgbToYuyv(rgb, width, height, out);
  return out;
}

void rgbToYuyv(const std::vector<std::uint8_t>& rgb, int width, int height,
               std::vector<std::uint8_t>& out) {
  out.resize(static_cast<std::size_t>(width) * height * 2);
  for (std::size_t p = 0; p + 1 < static_cast<std::size_t>(width) * height; p += 2) {
    const Yuv a = rgbToYuv(rgb[3 * p], rgb[3 * p + 1], rgb[3 * p + 2]);
    const Yuv b = rgbToYuv(rgb[3 * p + 3], rgb[3 * p + 4], rgb[3 * p + 5]);
    out[2 * p] = a.y;
    out[2 * p + 1] = static_cast<std::uint8_t>((a.u + b.u + 1) / 2);
    out[2 * p + 2] = b.y;
    out[2 * p + 3] = static_cast<std::uint8_t>((a.v + b.v + 1) / 2);
  }
}

std::optional<double> trueRange(const Scene& scene, const Eigen::Vector3d& cam, double angle_rad,
                                const std::string& type, double max_range_m) {
  return trueRangeFrom(scene, cam, Eigen::Vector2d::Zero(), angle_rad, type, max_range_m);
}

std::optional<double> trueRangeFrom(const Scene& scene, const Eigen::Vector3d& cam,
                                    const Eigen::Vector2d& origin, double angle_rad,
                                    const std::string& type, double max_range_m) {
  const Eigen::Vector2d dir(std::cos(angle_rad), std::sin(angle_rad));
  Prepared prepared;
  prepared.prepare(scene);
  // Which surface hides floor point P(s) from the camera (nullptr: none).
  auto hider = [&](double s) -> const Surface* {
    const Eigen::Vector3d p(origin.x() + s * dir.x(), origin.y() + s * dir.y(), 0.0);
    const Eigen::Vector3d seg = p - cam;
    const double len = seg.norm();
    const Hit hit = castPrepared(prepared, cam, seg / len);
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
