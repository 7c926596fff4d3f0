#include "vsonar/sim/render.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "raycast.hpp"
#include "vsonar/angles.hpp"

namespace vsonar::sim {
namespace {

using internal::castPrepared;
using internal::kFloorMaterial;
using internal::kInf;
using internal::kSkyMaterial;
using internal::Prepared;
using internal::PreparedBox;
using internal::PreparedHit;

constexpr int kMaxShadowSamples = 32;
constexpr int kDynamicSamples = 8;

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

std::uint32_t hash3(std::int64_t x, std::int64_t y, std::uint32_t seed) {
  std::uint64_t h = static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ull ^
                    static_cast<std::uint64_t>(y) * 0xC2B2AE3D27D4EB4Full ^
                    (static_cast<std::uint64_t>(seed) + 0x165667B19E3779F9ull);
  h ^= h >> 29;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 32;
  return static_cast<std::uint32_t>(h);
}

// Smooth value noise in [-1, 1]: random values on the integer lattice,
// interpolated with a smoothstep.
double valueNoise(double x, double y, std::uint32_t seed) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  const double tx = x - fx, ty = y - fy;
  const double sx = tx * tx * (3 - 2 * tx), sy = ty * ty * (3 - 2 * ty);
  auto v = [&](std::int64_t a, std::int64_t b) {
    return hash3(a, b, seed) * (2.0 / 4294967295.0) - 1.0;
  };
  const double a = v(ix, iy) + sx * (v(ix + 1, iy) - v(ix, iy));
  const double b = v(ix, iy + 1) + sx * (v(ix + 1, iy + 1) - v(ix, iy + 1));
  return a + sy * (b - a);
}

double textureFactor(const FloorTexture& t, const Eigen::Vector2d& p) {
  double f = 1.0;
  if (t.fine > 0) f += t.fine * valueNoise(p.x() / t.fine_cell_m, p.y() / t.fine_cell_m, t.seed);
  if (t.patches > 0) {
    // Two scales: broad darker and lighter areas, and smaller worn spots in them.
    const double c = t.patch_cell_m;
    f += t.patches * (0.65 * valueNoise(p.x() / c, p.y() / c, t.seed + 101) +
                      0.35 * valueNoise(p.x() / (0.35 * c), p.y() / (0.35 * c), t.seed + 202));
  }
  return std::max(0.05, f);
}

bool hasTexture(const FloorTexture& t) { return t.fine > 0 || t.patches > 0; }

// How much of area light L's intensity reaches point p with normal n: the
// inverse square of the distance, the cosines at the surface and at the
// (downward facing, Lambertian) emitter, normalised to 1 on the floor under it.
double lightGain(const AreaLight& L, const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  // h²/d² · cos_n · cos_l with cos_n = n·v/d and cos_l = v_z/d: no square root needed.
  const Eigen::Vector3d v = L.centre - p;
  const double nv = n.dot(v), vz = v.z();
  if (nv <= 0 || vz <= 0) return 0.0;
  const double d2 = v.squaredNorm(), h = L.centre.z();
  return h * h * nv * vz / (d2 * d2);
}

// Irradiance (linear RGB) at p with normal n, without shadows or brightness.
// On an object (not shadowed), lights that reach only part of the room (the
// sun through a window) count by their share.
Eigen::Vector3d lightAt(const Scene& s, const RenderOptions& o, const Eigen::Vector3d& p,
                        const Eigen::Vector3d& n, bool object = false) {
  if (s.lighting.lights.empty()) {
    double shade = o.ambient + o.diffuse * std::max(0.0, n.dot(-s.light_dir.normalized()));
    // The room's lamp: light falls off with the squared distance from the
    // point under it, so the floor is not one colour.
    shade *= std::max(0.0, 1.0 - s.lamp_falloff * (p.head<2>() - s.lamp_xy).squaredNorm());
    return Eigen::Vector3d::Constant(shade);
  }
  Eigen::Vector3d e = s.lighting.ambient * s.lighting.ambient_rgb;
  for (const AreaLight& L : s.lighting.lights)
    e += (object ? L.object_share : 1.0) * L.intensity * lightGain(L, p, n) * L.rgb;
  return e;
}

// Points on the unit disc, evenly spread (Vogel's spiral).
const std::array<Eigen::Vector2d, kMaxShadowSamples>& discPattern(int n) {
  static std::array<std::array<Eigen::Vector2d, kMaxShadowSamples>, kMaxShadowSamples + 1> cache =
      [] {
        std::array<std::array<Eigen::Vector2d, kMaxShadowSamples>, kMaxShadowSamples + 1> c{};
        for (int m = 1; m <= kMaxShadowSamples; ++m) {
          for (int k = 0; k < m; ++k) {
            const double r = std::sqrt((k + 0.5) / m), a = k * 2.399963229728653;
            c[static_cast<std::size_t>(m)][static_cast<std::size_t>(k)] = {r * std::cos(a),
                                                                           r * std::sin(a)};
          }
        }
        return c;
      }();
  return cache[static_cast<std::size_t>(std::clamp(n, 1, kMaxShadowSamples))];
}

// Sample u of the unit disc pattern on light L's disc, turned by (ca, sa).
Eigen::Vector3d discPoint(const AreaLight& L, const Eigen::Vector2d& u, double ca, double sa) {
  return L.centre +
         L.radius_m * Eigen::Vector3d(ca * u.x() - sa * u.y(), sa * u.x() + ca * u.y(), 0.0);
}

// The floor region (2D box) whose view of light L an object inside the 3D box
// [lo, hi] may block; false when unbounded (the object reaches the light's height).
bool shadowFootprint(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const AreaLight& L,
                     Eigen::Vector2d& flo, Eigen::Vector2d& fhi) {
  const double H = L.centre.z();
  if (hi.z() >= H - 1e-3) return false;
  flo = lo.head<2>();
  fhi = hi.head<2>();
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d x((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(),
                            (c & 4) ? hi.z() : lo.z());
    const double k = H / (H - x.z());
    for (int q = 0; q < 4; ++q) {
      const Eigen::Vector2d qp =
          L.centre.head<2>() +
          Eigen::Vector2d((q & 1) ? L.radius_m : -L.radius_m, (q & 2) ? L.radius_m : -L.radius_m);
      const Eigen::Vector2d p = qp + (x.head<2>() - qp) * k;
      flo = flo.cwiseMin(p);
      fhi = fhi.cwiseMax(p);
    }
  }
  return true;
}

void boxBounds(const PreparedBox& b, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  const double ex = std::abs(b.c) * b.half.x() + std::abs(b.s) * b.half.y();
  const double ey = std::abs(b.s) * b.half.x() + std::abs(b.c) * b.half.y();
  lo = b.centre - Eigen::Vector3d(ex, ey, b.half.z());
  hi = b.centre + Eigen::Vector3d(ex, ey, b.half.z());
}

// One object for the shadow pass: its bounds and how a segment tests it.
struct Occluder {
  Eigen::Vector3d lo, hi;
  Eigen::Vector3d centre{0, 0, 0};  // of its bounding sphere (set by finish())
  double radius = 0.0;
  void finish() {
    centre = 0.5 * (lo + hi);
    radius = 0.5 * (hi - lo).norm();
  }
  const PreparedBox* box = nullptr;
  const Cylinder* cylinder = nullptr;
  const Sphere* sphere = nullptr;
  bool hits(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double len) const {
    double t = 0;
    Eigen::Vector3d n;
    if (box) return internal::hitBox(*box, o, d, len, t, n);
    if (cylinder) return internal::hitCylinder(*cylinder, o, d, len, t, n);
    return internal::hitSphere(*sphere, o, d, t, n) && t < len;
  }
};

}  // namespace

Eigen::Vector3d lightColour(double kelvin) {
  // A fit to the Planckian locus in display sRGB (T. Helland), linearised and
  // taken relative to 6500 K, luminance 1.
  auto srgb = [](double k) {
    const double t = std::clamp(k, 1500.0, 15000.0) / 100.0;
    double r, g, b;
    if (t <= 66) {
      r = 255;
      g = 99.4708025861 * std::log(t) - 161.1195681661;
      b = t <= 19 ? 0 : 138.5177312231 * std::log(t - 10) - 305.0447927307;
    } else {
      r = 329.698727446 * std::pow(t - 60, -0.1332047592);
      g = 288.1221695283 * std::pow(t - 60, -0.0755148492);
      b = 255;
    }
    Eigen::Vector3d c(r, g, b);
    for (int i = 0; i < 3; ++i) c[i] = std::pow(std::clamp(c[i], 1.0, 255.0) / 255.0, 2.2);
    return c;
  };
  const Eigen::Vector3d c = srgb(kelvin).cwiseQuotient(srgb(6500.0));
  return c / (0.2126 * c.x() + 0.7152 * c.y() + 0.0722 * c.z());
}

RenderOptions RenderOptions::plain() {
  RenderOptions o;
  o.shadows = false;
  o.floor_texture = false;
  o.antialias = false;
  o.blur = 0.0;
  o.vignetting = 0.0;
  o.gamma = 1.0;
  o.shot_noise = 0.0;
  return o;
}

Status RenderOptions::validate() const {
  if (shadow_samples < 1 || shadow_samples > kMaxShadowSamples)
    return Error{"render: shadow_samples must be 1..32"};
  if (!(blur >= 0 && blur <= 1)) return Error{"render: blur must be in [0, 1]"};
  if (!(vignetting >= 0 && vignetting < 1)) return Error{"render: vignetting must be in [0, 1)"};
  if (!(gamma >= 1 && gamma <= 3)) return Error{"render: gamma must be in [1, 3]"};
  if (!(exposure > 0 && exposure < 100)) return Error{"render: exposure must be in (0, 100)"};
  if (!(white_balance.minCoeff() > 0 && white_balance.maxCoeff() < 100))
    return Error{"render: white_balance gains must be in (0, 100)"};
  if (!(noise_sigma >= 0 && noise_sigma <= 100 && shot_noise >= 0 && shot_noise <= 100))
    return Error{"render: noise_sigma and shot_noise must be in [0, 100]"};
  return okStatus();
}

FloorLighting FloorLighting::build(const Scene& scene, const RenderOptions& options,
                                   const std::vector<int>& dynamic_boxes) {
  FloorLighting out;
  out.dynamic_ = dynamic_boxes;
  const bool lights = !scene.lighting.lights.empty();
  const bool texture = options.floor_texture && hasTexture(scene.floor_texture);
  out.shadows_ = options.shadows && lights;
  if (!lights && !texture) return out;  // the plain model needs no map
  // The map covers the floor's extent, or (an endless floor) what stands on it.
  Eigen::Vector2d lo(kInf, kInf), hi(-kInf, -kInf);
  auto grow = [&](const Eigen::Vector2d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  if (!scene.floor_extent.empty()) {
    for (const Eigen::Vector2d& p : scene.floor_extent) grow(p);
  } else {
    grow({-3, -3});
    grow({3, 3});
    for (const Box& b : scene.boxes) grow(b.centre);
    for (const Cylinder& c : scene.cylinders) grow(c.centre);
    for (const FloorRegion& r : scene.regions) {
      for (const Eigen::Vector2d& p : r.polygon) grow(p);
      if (r.ring) grow(r.ring->centre);
    }
    lo -= Eigen::Vector2d(1, 1);
    hi += Eigen::Vector2d(1, 1);
  }
  lo -= Eigen::Vector2d(0.05, 0.05);
  hi += Eigen::Vector2d(0.05, 0.05);
  const Eigen::Vector2d size = hi - lo;
  // 1 cm cells up to 600,000 of them (60 m²), coarser beyond, at most 2,000 a side.
  out.cell_m_ = std::max({0.01, std::sqrt(size.x() * size.y() / 6e5), size.maxCoeff() / 2000});
  out.nx_ = static_cast<int>(std::ceil(size.x() / out.cell_m_)) + 1;
  out.ny_ = static_cast<int>(std::ceil(size.y() / out.cell_m_)) + 1;
  out.origin_ = lo;
  const std::size_t n = static_cast<std::size_t>(out.nx_) * static_cast<std::size_t>(out.ny_);
  std::vector<double> e(3 * n);
  auto cellPoint = [&](int i, int j) {
    return Eigen::Vector3d(lo.x() + i * out.cell_m_, lo.y() + j * out.cell_m_, 0.0);
  };
  const Eigen::Vector3d up(0, 0, 1);
  if (!lights) {
    for (int j = 0; j < out.ny_; ++j)
      for (int i = 0; i < out.nx_; ++i) {
        const Eigen::Vector3d l = lightAt(scene, options, cellPoint(i, j), up);
        const std::size_t c = static_cast<std::size_t>(j) * out.nx_ + i;
        for (int k = 0; k < 3; ++k) e[3 * c + k] = l[k];
      }
  } else {
    const Eigen::Vector3d ambient = scene.lighting.ambient * scene.lighting.ambient_rgb;
    for (std::size_t c = 0; c < n; ++c)
      for (int k = 0; k < 3; ++k) e[3 * c + k] = ambient[k];
    Prepared prepared;
    prepared.prepare(scene, nullptr, &out.dynamic_, /*split=*/true);
    std::vector<Occluder> occluders;
    // The shadow casters first: a window wall darkens most cells at once, and a
    // cell dark for every sample is not tested again.
    std::vector<PreparedBox> casters;  // never seen, only shadowing
    for (const Box& b : scene.shadow_casters) casters.push_back(internal::preparedBox(b));
    for (const PreparedBox& b : casters) {
      Occluder o;
      boxBounds(b, o.lo, o.hi);
      o.box = &b;
      occluders.push_back(o);
    }
    for (const PreparedBox& b : prepared.boxes) {
      Occluder o;
      boxBounds(b, o.lo, o.hi);
      o.box = &b;
      occluders.push_back(o);
    }
    for (const internal::PreparedCylinder& c : prepared.cylinders) {
      Occluder o;
      const Cylinder& cy = *c.cylinder;
      o.lo = {cy.centre.x() - cy.radius, cy.centre.y() - cy.radius, 0.0};
      o.hi = {cy.centre.x() + cy.radius, cy.centre.y() + cy.radius, cy.height};
      o.cylinder = &cy;
      occluders.push_back(o);
    }
    for (const internal::PreparedSphere& s : prepared.spheres) {
      Occluder o;
      o.lo = s.sphere->centre - Eigen::Vector3d::Constant(s.sphere->radius);
      o.hi = s.sphere->centre + Eigen::Vector3d::Constant(s.sphere->radius);
      o.sphere = s.sphere;
      occluders.push_back(o);
    }
    for (Occluder& o : occluders) o.finish();
    std::vector<std::uint32_t> mask(out.shadows_ ? n : 0);
    for (std::size_t li = 0; li < scene.lighting.lights.size(); ++li) {
      const AreaLight& L = scene.lighting.lights[li];
      const int samples = std::clamp(
          L.shadow_samples > 0 ? L.shadow_samples : options.shadow_samples, 1, kMaxShadowSamples);
      const auto& pattern = discPattern(samples);
      const std::uint32_t all = samples >= 32 ? 0xFFFFFFFFu : (1u << samples) - 1u;
      if (out.shadows_) {
        std::fill(mask.begin(), mask.end(), 0u);
        for (const Occluder& o : occluders) {
          Eigen::Vector2d flo, fhi;
          int i0 = 0, i1 = out.nx_ - 1, j0 = 0, j1 = out.ny_ - 1;
          if (shadowFootprint(o.lo, o.hi, L, flo, fhi)) {
            i0 = std::max(i0, static_cast<int>(std::floor((flo.x() - lo.x()) / out.cell_m_)));
            i1 = std::min(i1, static_cast<int>(std::ceil((fhi.x() - lo.x()) / out.cell_m_)));
            j0 = std::max(j0, static_cast<int>(std::floor((flo.y() - lo.y()) / out.cell_m_)));
            j1 = std::min(j1, static_cast<int>(std::ceil((fhi.y() - lo.y()) / out.cell_m_)));
          }
          for (int j = j0; j <= j1; ++j) {
            for (int i = i0; i <= i1; ++i) {
              std::uint32_t& m = mask[static_cast<std::size_t>(j) * out.nx_ + i];
              if (m == all) continue;
              const Eigen::Vector3d p = cellPoint(i, j) + Eigen::Vector3d(0, 0, 1e-4);
              // No sample can be blocked when the cone from the cell to the
              // light's disc misses the object's bounding sphere: with d the
              // sphere centre's distance from the axis (nearest at t), every
              // ray to the disc keeps at least d·sqrt(1 − R²/|axis|²) − R·t off it.
              const Eigen::Vector3d axis = L.centre - p;
              const double axis2 = axis.squaredNorm();
              const double t = std::clamp((o.centre - p).dot(axis) / axis2, 0.0, 1.0);
              const double reach = o.radius + L.radius_m * t;
              const double keep = 1.0 - L.radius_m * L.radius_m / axis2;
              if (keep > 0 && (p + t * axis - o.centre).squaredNorm() * keep > reach * reach)
                continue;
              // Each cell turns the sample pattern by its own angle: penumbrae
              // are smooth noise rather than `samples` visible bands.
              const double a =
                  hash3(i, j, 77u + static_cast<std::uint32_t>(li)) * (2 * kPi / 4294967295.0);
              const double ca = std::cos(a), sa = std::sin(a);
              for (int s = 0; s < samples; ++s) {
                if (m & (1u << s)) continue;
                const Eigen::Vector2d& u = pattern[static_cast<std::size_t>(s)];
                const Eigen::Vector3d seg = discPoint(L, u, ca, sa) - p;
                const double len = seg.norm();
                if (o.hits(p, seg / len, len)) m |= 1u << s;
              }
            }
          }
        }
      }
      const bool keep = out.shadows_ && !out.dynamic_.empty();  // for the movers' shadows
      if (keep) out.visibility_.resize(n * scene.lighting.lights.size(), 255);
      for (int j = 0; j < out.ny_; ++j) {
        for (int i = 0; i < out.nx_; ++i) {
          const std::size_t c = static_cast<std::size_t>(j) * out.nx_ + i;
          double v = L.intensity * lightGain(L, cellPoint(i, j), up);
          if (out.shadows_) {
            const double visible = 1.0 - static_cast<double>(__builtin_popcount(mask[c])) / samples;
            v *= visible;
            if (keep)
              out.visibility_[li * n + c] = static_cast<std::uint8_t>(std::lround(255 * visible));
          }
          for (int k = 0; k < 3; ++k) e[3 * c + k] += v * L.rgb[k];
        }
      }
    }
  }
  out.rgb_.resize(3 * n);
  out.inv_cell_ = 1.0 / out.cell_m_;
  std::vector<double> tex(n, 1.0);
  double brightest = 0.0;
  for (int j = 0; j < out.ny_; ++j) {
    for (int i = 0; i < out.nx_; ++i) {
      const std::size_t c = static_cast<std::size_t>(j) * out.nx_ + i;
      if (texture) tex[c] = textureFactor(scene.floor_texture, cellPoint(i, j).head<2>());
      for (int k = 0; k < 3; ++k) brightest = std::max(brightest, e[3 * c + k] * tex[c]);
    }
  }
  // 1/16384 per step, coarser only for floors lit brighter than 4.
  const double unit = std::max(1.0 / 16384.0, brightest / 65000.0);
  out.unit_ = static_cast<float>(unit);
  for (std::size_t c = 0; c < n; ++c)
    for (int k = 0; k < 3; ++k)
      out.rgb_[3 * c + k] =
          static_cast<std::uint16_t>(std::clamp(e[3 * c + k] * tex[c] / unit + 0.5, 0.0, 65535.0));
  if (!out.visibility_.empty()) out.texture_.assign(tex.begin(), tex.end());
  return out;
}

bool FloorLighting::staticShare(const Eigen::Vector2d& p, int light, float& texture,
                                float& visible) const {
  if (visibility_.empty() || light < 0) return false;
  const long i = std::lround((p.x() - origin_.x()) * inv_cell_);
  const long j = std::lround((p.y() - origin_.y()) * inv_cell_);
  if (i < 0 || j < 0 || i >= nx_ || j >= ny_) return false;
  const std::size_t c = static_cast<std::size_t>(j) * nx_ + static_cast<std::size_t>(i);
  const std::size_t n = static_cast<std::size_t>(nx_) * ny_;
  if ((static_cast<std::size_t>(light) + 1) * n > visibility_.size()) return false;
  texture = static_cast<float>(texture_[c]);
  visible = visibility_[static_cast<std::size_t>(light) * n + c] / 255.0f;
  return true;
}

struct Renderer::Impl {
  int width = 0, height = 0;
  std::vector<Eigen::Vector3d> rays;  // unit, optical frame; zero where the model has none
  double tan_x = 0, tan_y = 0;        // the widest |x/z|, |y/z| of any ray: the view's pyramid
  Prepared prepared;
  // Tiles of kTile x kTile pixels, each with the cone that holds its rays and
  // those of the pixels around it; per frame, the objects each tile can see.
  static constexpr int kTile = 8;
  struct TileCone {
    Eigen::Vector3d axis{0, 0, 1};
    double cos_half = 1.0, sin_half = 0.0;
    bool any = false;
  };
  int tiles_x = 0, tiles_y = 0;
  std::vector<TileCone> cones;
  std::vector<internal::ObjectSubset> tile_objects;
  bool tiles_culled = false;
  void cullPerTile(const PlacedCamera& camera);
  struct Material {
    Eigen::Vector3f albedo;  // linear
    std::uint8_t label = 255;
  };
  std::vector<Material> materials;
  std::vector<float> light;  // linear RGB per pixel
  std::vector<float> scratch;
  std::vector<std::uint32_t> material_of;
  std::vector<std::uint8_t> edge;
  std::vector<std::uint8_t> ring1, ring2;  // a partial frame's pixels, dilated by 1 and 2
  std::vector<float> vignette;
  double vignette_for = -1.0;
  std::vector<float> encode;  // linear [0, 1] in 16,384 steps → 0..255
  double encode_for = 0.0;
  std::array<float, 256> sigma{};
  double sigma_for_read = -1.0, sigma_for_shot = -1.0;
  FloorLighting own_lighting;

  // A dynamic box's shadow from one light, this frame.
  struct DynamicShadow {
    PreparedBox box;
    Eigen::Vector2d lo, hi;
    const AreaLight* light;
    int light_index;
    bool bounded;
  };
  std::vector<DynamicShadow> dynamic;

  Eigen::Vector3d rayAt(int u, int v, double du, double dv) const;
  Eigen::Vector3f shade(const Scene& scene, const RenderOptions& o, const FloorLighting* fl,
                        const PreparedHit& hit, const Eigen::Vector3d& origin,
                        const Eigen::Vector3d& dir, double brightness) const;
};

Renderer::Renderer(const CameraModel& model) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.width = model.width();
  m.height = model.height();
  m.rays.resize(static_cast<std::size_t>(m.width) * m.height);
  for (int v = 0; v < m.height; ++v) {
    for (int u = 0; u < m.width; ++u) {
      const std::optional<Eigen::Vector3d> ray = model.pixelToRay({u, v});
      m.rays[static_cast<std::size_t>(v) * m.width + u] =
          ray ? ray->normalized() : Eigen::Vector3d(0, 0, 0);
      if (ray && ray->z() > 0) {
        m.tan_x = std::max(m.tan_x, std::abs(ray->x() / ray->z()));
        m.tan_y = std::max(m.tan_y, std::abs(ray->y() / ray->z()));
      }
    }
  }
  constexpr int T = Impl::kTile;
  m.tiles_x = (m.width + T - 1) / T;
  m.tiles_y = (m.height + T - 1) / T;
  m.cones.resize(static_cast<std::size_t>(m.tiles_x) * m.tiles_y);
  m.tile_objects.resize(m.cones.size());
  for (int ty = 0; ty < m.tiles_y; ++ty) {
    for (int tx = 0; tx < m.tiles_x; ++tx) {
      Impl::TileCone& cone = m.cones[static_cast<std::size_t>(ty) * m.tiles_x + tx];
      const int u0 = std::max(0, tx * T - 1), u1 = std::min(m.width - 1, tx * T + T);
      const int v0 = std::max(0, ty * T - 1), v1 = std::min(m.height - 1, ty * T + T);
      Eigen::Vector3d sum(0, 0, 0);
      for (int v = v0; v <= v1; ++v)
        for (int u = u0; u <= u1; ++u) sum += m.rays[static_cast<std::size_t>(v) * m.width + u];
      if (sum.norm() < 1e-9) continue;
      cone.axis = sum.normalized();
      cone.any = true;
      for (int v = v0; v <= v1; ++v) {
        for (int u = u0; u <= u1; ++u) {
          const Eigen::Vector3d& r = m.rays[static_cast<std::size_t>(v) * m.width + u];
          if (r.squaredNorm() < 0.5) continue;
          cone.cos_half = std::min(cone.cos_half, cone.axis.dot(r));
        }
      }
      cone.cos_half = std::max(-1.0, cone.cos_half - 1e-9);
      cone.sin_half = std::sqrt(std::max(0.0, 1 - cone.cos_half * cone.cos_half));
    }
  }
}

void Renderer::Impl::cullPerTile(const PlacedCamera& camera) {
  for (internal::ObjectSubset& t : tile_objects) t.clear();
  // Indices are 16 bits: a scene of more objects is cast against all of them.
  tiles_culled = prepared.boxes.size() <= 65535 && prepared.cylinders.size() <= 65535 &&
                 prepared.spheres.size() <= 65535;
  if (!tiles_culled) return;
  const Eigen::Isometry3d& optical_T_robot = camera.opticalTRobot();
  auto add = [&](const Eigen::Vector3d& centre, double radius, auto&& push) {
    const Eigen::Vector3d c = optical_T_robot * centre;
    const double dist = c.norm();
    const bool everywhere = dist <= radius * 1.0001 + 1e-6;
    const double sinb = everywhere ? 1.0 : radius / dist, cosb = std::sqrt(1 - sinb * sinb);
    const Eigen::Vector3d dir = everywhere ? Eigen::Vector3d(0, 0, 1) : Eigen::Vector3d(c / dist);
    for (std::size_t t = 0; t < cones.size(); ++t) {
      const TileCone& cone = cones[t];
      if (!cone.any) continue;
      // Sphere and cone meet when the angle to its centre <= half angle + its angular radius.
      if (everywhere || cone.axis.dot(dir) >= cone.cos_half * cosb - cone.sin_half * sinb - 1e-9)
        push(tile_objects[t]);
    }
  };
  for (std::size_t i = 0; i < prepared.boxes.size(); ++i)
    add(prepared.boxes[i].centre, prepared.boxes[i].r,
        [&](internal::ObjectSubset& t) { t.boxes.push_back(static_cast<std::uint16_t>(i)); });
  for (std::size_t i = 0; i < prepared.cylinders.size(); ++i) {
    const Cylinder& c = *prepared.cylinders[i].cylinder;
    add({c.centre.x(), c.centre.y(), 0.5 * c.height}, std::hypot(c.radius, 0.5 * c.height),
        [&](internal::ObjectSubset& t) { t.cylinders.push_back(static_cast<std::uint16_t>(i)); });
  }
  for (std::size_t i = 0; i < prepared.spheres.size(); ++i)
    add(prepared.spheres[i].sphere->centre, prepared.spheres[i].sphere->radius,
        [&](internal::ObjectSubset& t) { t.spheres.push_back(static_cast<std::uint16_t>(i)); });
}

Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

// The ray through (u + du, v + dv), |du|, |dv| < 1: bilinear between the
// pixels' own rays (exact enough for anti-aliasing, also under distortion).
Eigen::Vector3d Renderer::Impl::rayAt(int u, int v, double du, double dv) const {
  const Eigen::Vector3d& r00 = rays[static_cast<std::size_t>(v) * width + u];
  const int u1 = std::clamp(u + (du < 0 ? -1 : 1), 0, width - 1);
  const int v1 = std::clamp(v + (dv < 0 ? -1 : 1), 0, height - 1);
  const Eigen::Vector3d& r10 = rays[static_cast<std::size_t>(v) * width + u1];
  const Eigen::Vector3d& r01 = rays[static_cast<std::size_t>(v1) * width + u];
  const Eigen::Vector3d& r11 = rays[static_cast<std::size_t>(v1) * width + u1];
  if (r10.z() <= 0 || r01.z() <= 0 || r11.z() <= 0) return r00;
  const double a = std::abs(du), b = std::abs(dv);
  return ((1 - a) * (1 - b) * r00 + a * (1 - b) * r10 + (1 - a) * b * r01 + a * b * r11)
      .normalized();
}

Eigen::Vector3f Renderer::Impl::shade(const Scene& scene, const RenderOptions& o,
                                      const FloorLighting* fl, const PreparedHit& hit,
                                      const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                      double brightness) const {
  const Material& mat = materials[static_cast<std::size_t>(hit.material)];
  if (hit.material == kSkyMaterial) return mat.albedo * static_cast<float>(brightness);
  const Eigen::Vector3d p = origin + hit.t * dir;
  Eigen::Vector3f e;
  if (!hit.is_floor)
    e = lightAt(scene, o, p, hit.normal, /*object=*/true).cast<float>();
  else if (!(fl && fl->lookup(p.head<2>(), e)))
    e = lightAt(scene, o, p, hit.normal).cast<float>();
  if (hit.is_floor && !dynamic.empty()) {
    // Walking robots' shadows, found per frame.
    const auto& pattern = discPattern(kDynamicSamples);
    const Eigen::Vector3d from = p + Eigen::Vector3d(0, 0, 1e-4);
    for (const DynamicShadow& d : dynamic) {
      if (d.bounded &&
          (p.x() < d.lo.x() || p.y() < d.lo.y() || p.x() > d.hi.x() || p.y() > d.hi.y()))
        continue;
      const AreaLight& L = *d.light;
      int blocked = 0;
      const double a = hash3(static_cast<std::int64_t>(p.x() * 1e3),
                             static_cast<std::int64_t>(p.y() * 1e3), 5u) *
                       (2 * kPi / 4294967295.0);
      const double ca = std::cos(a), sa = std::sin(a);
      for (int s = 0; s < kDynamicSamples; ++s) {
        const Eigen::Vector3d seg =
            discPoint(L, pattern[static_cast<std::size_t>(s)], ca, sa) - from;
        const double len = seg.norm();
        double t = 0;
        Eigen::Vector3d n;
        blocked += internal::hitBox(d.box, from, seg / len, len, t, n);
      }
      if (blocked == 0) continue;
      // What the map holds of this light here (its static shadows and the
      // floor's texture already applied) loses the robot's share.
      float texture = 1.0f, visible = 1.0f;
      if (fl != nullptr) fl->staticShare(p.head<2>(), d.light_index, texture, visible);
      const double lost =
          L.intensity * lightGain(L, p, hit.normal) * texture * visible * blocked / kDynamicSamples;
      e = (e - (lost * L.rgb).cast<float>()).cwiseMax(0.0f);
    }
  }
  return mat.albedo.cwiseProduct(e) * static_cast<float>(brightness);
}

void Renderer::render(const Scene& scene, const PlacedCamera& camera, const RenderOptions& options,
                      std::vector<std::uint8_t>& rgb, std::vector<std::uint8_t>* labels,
                      const std::vector<std::string>& class_names, const FloorLighting* lighting,
                      RenderStats* stats, const std::vector<std::uint8_t>* only) {
  Impl& m = *impl_;
  const int w = m.width, h = m.height;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  rgb.resize(n * 3);
  if (labels != nullptr) labels->assign(n, 255);
  // Only some pixels wanted: those, the ring around them that anti-aliasing
  // and the blur read (2 px), and the grid the frame's statistics come from.
  const bool partial = only != nullptr && only->size() == n;
  if (partial) {
    auto dilate = [&](const std::vector<std::uint8_t>& in, std::vector<std::uint8_t>& out) {
      out.assign(n, 0);
      for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u) {
          if (!in[static_cast<std::size_t>(v) * w + u]) continue;
          for (int y = std::max(0, v - 1); y <= std::min(h - 1, v + 1); ++y)
            for (int x = std::max(0, u - 1); x <= std::min(w - 1, u + 1); ++x)
              out[static_cast<std::size_t>(y) * w + x] = 1;
        }
    };
    dilate(*only, m.ring1);
    dilate(m.ring1, m.ring2);
  }
  auto wanted = [&](std::size_t i) { return !partial || (*only)[i] != 0; };
  auto inRing1 = [&](std::size_t i) { return !partial || m.ring1[i] != 0; };
  auto inRing2 = [&](std::size_t i) { return !partial || m.ring2[i] != 0; };
  auto onGrid = [](int u, int v) { return (u & 7) == 4 && (v & 7) == 4; };
  const internal::InView in_view{&camera, m.tan_x, m.tan_y};
  m.prepared.prepare(scene, &in_view, nullptr, /*split=*/true);
  m.cullPerTile(camera);
  auto tileOf = [&](int u, int v) -> const internal::ObjectSubset* {
    if (!m.tiles_culled) return nullptr;
    return &m.tile_objects[static_cast<std::size_t>(v / Impl::kTile) * m.tiles_x + u / Impl::kTile];
  };

  // The floor's light: given, or found for this frame when the scene needs it.
  if (lighting == nullptr && (!scene.lighting.lights.empty() ||
                              (options.floor_texture && hasTexture(scene.floor_texture)))) {
    m.own_lighting = FloorLighting::build(scene, options);
    lighting = &m.own_lighting;
  }
  const FloorLighting* fl = lighting != nullptr && !lighting->empty() ? lighting : nullptr;
  m.dynamic.clear();
  if (fl != nullptr && fl->shadows()) {
    for (int b : fl->dynamicBoxes()) {
      if (b < 0 || b >= static_cast<int>(scene.boxes.size())) continue;
      Impl::DynamicShadow d;
      d.box = internal::preparedBox(scene.boxes[static_cast<std::size_t>(b)]);
      Eigen::Vector3d lo, hi;
      boxBounds(d.box, lo, hi);
      for (std::size_t li = 0; li < scene.lighting.lights.size(); ++li) {
        const AreaLight& L = scene.lighting.lights[li];
        d.light = &L;
        d.light_index = static_cast<int>(li);
        d.bounded = shadowFootprint(lo, hi, L, d.lo, d.hi);
        m.dynamic.push_back(d);
      }
    }
  }

  // Each surface's linear albedo and label, found once per frame.
  const double gamma = options.gamma;
  m.materials.resize(m.prepared.surfaces.size());
  for (std::size_t i = 0; i < m.prepared.surfaces.size(); ++i) {
    const Surface* s = m.prepared.surfaces[i];
    Impl::Material& mat = m.materials[i];
    for (int c = 0; c < 3; ++c)
      mat.albedo[c] =
          static_cast<float>(std::pow(std::clamp(s->rgb[c], 0.0, 255.0) / 255.0, gamma));
    mat.label = 255;
    const auto it = std::find(class_names.begin(), class_names.end(), s->color_class);
    if (it != class_names.end() && it - class_names.begin() < 255)
      mat.label = static_cast<std::uint8_t>(it - class_names.begin());
  }

  const Eigen::Vector3d origin = camera.position();
  const Eigen::Matrix3d R = camera.robotTOptical().linear();
  const double brightness = scene.lighting.brightness;
  m.light.resize(n * 3);
  m.material_of.resize(n);
  Eigen::Vector3d grid_sum(0, 0, 0);
  int grid_count = 0;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const bool grid = onGrid(u, v);
      if (!grid && !inRing2(i)) continue;
      const Eigen::Vector3d& ray = m.rays[i];
      Eigen::Vector3f e;
      std::uint32_t mat = kSkyMaterial;
      if (ray.z() > 0) {
        const Eigen::Vector3d d = R * ray;
        const PreparedHit hit = castPrepared(m.prepared, origin, d, tileOf(u, v));
        mat = static_cast<std::uint32_t>(hit.material);
        e = m.shade(scene, options, fl, hit, origin, d, brightness);
      } else {
        e = m.materials[kSkyMaterial].albedo * static_cast<float>(brightness);
      }
      m.material_of[i] = mat;
      m.light[3 * i] = e[0];
      m.light[3 * i + 1] = e[1];
      m.light[3 * i + 2] = e[2];
      if (labels != nullptr) (*labels)[i] = m.materials[mat].label;
      if (grid) {
        grid_sum += e.cast<double>();
        ++grid_count;
      }
    }
  }

  if (options.antialias) {
    // Where a neighbour sees another surface, the pixel is the mean of four
    // rays on a rotated grid (RGSS: four distinct positions across an edge of
    // any direction, out to 3/8 px of the centre), its centre ray dropped.
    m.edge.assign(n, 0);
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * w + u;
        if (!inRing2(i)) continue;
        if (u + 1 < w && inRing2(i + 1) && m.material_of[i] != m.material_of[i + 1])
          m.edge[i] = m.edge[i + 1] = 1;
        if (v + 1 < h && inRing2(i + w) && m.material_of[i] != m.material_of[i + w])
          m.edge[i] = m.edge[i + w] = 1;
      }
    }
    constexpr double kOffsets[4][2] = {
        {0.125, 0.375}, {0.375, -0.125}, {-0.125, -0.375}, {-0.375, 0.125}};
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * w + u;
        if (!m.edge[i] || !inRing1(i) || m.rays[i].z() <= 0) continue;
        Eigen::Vector3f sum(0, 0, 0);
        for (const auto& off : kOffsets) {
          const Eigen::Vector3d d = R * m.rayAt(u, v, off[0], off[1]);
          const PreparedHit hit = castPrepared(m.prepared, origin, d, tileOf(u, v));
          sum += m.shade(scene, options, fl, hit, origin, d, brightness);
        }
        sum /= 4.0f;
        for (int c = 0; c < 3; ++c) m.light[3 * i + c] = sum[c];
      }
    }
  }

  if (options.blur > 0 && w > 2 && h > 2) {
    // Separable 3x3 binomial, in RGB triples: rows into scratch, then columns
    // mixed in. Border pixels repeat.
    m.scratch.resize(n * 3);
    const std::size_t row = 3 * static_cast<std::size_t>(w);
    for (int v = 0; v < h; ++v) {
      const float* in = &m.light[v * row];
      float* out = &m.scratch[v * row];
      for (int c = 0; c < 3; ++c) {
        out[c] = 0.75f * in[c] + 0.25f * in[3 + c];
        out[row - 3 + c] = 0.75f * in[row - 3 + c] + 0.25f * in[row - 6 + c];
      }
      for (std::size_t k = 3; k + 3 < row; ++k)
        out[k] = 0.25f * (in[k - 3] + in[k + 3]) + 0.5f * in[k];
    }
    const float b = static_cast<float>(options.blur);
    for (int v = 0; v < h; ++v) {
      const float* up = &m.scratch[(v > 0 ? v - 1 : v) * row];
      const float* mid = &m.scratch[v * row];
      const float* down = &m.scratch[(v + 1 < h ? v + 1 : v) * row];
      float* io = &m.light[v * row];
      for (std::size_t k = 0; k < row; ++k)
        io[k] += b * (0.25f * (up[k] + down[k]) + 0.5f * mid[k] - io[k]);
    }
  }

  // The camera: vignetting, exposure and white balance, encoding, noise.
  if (m.vignette_for != options.vignetting) {
    m.vignette.resize(n);
    const double cx = 0.5 * (w - 1), cy = 0.5 * (h - 1), r2 = cx * cx + cy * cy;
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u)
        m.vignette[static_cast<std::size_t>(v) * w + u] = static_cast<float>(
            1.0 -
            options.vignetting * ((u - cx) * (u - cx) + (v - cy) * (v - cy)) / std::max(r2, 1.0));
    m.vignette_for = options.vignetting;
  }
  constexpr int kSteps = 16383;
  if (m.encode_for != gamma) {
    m.encode.resize(kSteps + 1);
    for (int k = 0; k <= kSteps; ++k)
      m.encode[static_cast<std::size_t>(k)] =
          static_cast<float>(255.0 * std::pow(static_cast<double>(k) / kSteps, 1.0 / gamma));
    m.encode_for = gamma;
  }
  if (m.sigma_for_read != options.noise_sigma || m.sigma_for_shot != options.shot_noise) {
    for (int k = 0; k < 256; ++k)
      m.sigma[static_cast<std::size_t>(k)] = static_cast<float>(
          std::sqrt(options.noise_sigma * options.noise_sigma + options.shot_noise * k));
    m.sigma_for_read = options.noise_sigma;
    m.sigma_for_shot = options.shot_noise;
  }
  const std::array<float, 1024>& gauss = gaussianTable();
  const Eigen::Vector3f gain = (options.exposure * options.white_balance).cast<float>();
  const bool linear = gamma == 1.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!wanted(i)) continue;
    // Each pixel's noise from a hash of its index and the frame's seed (30
    // bits, 10 per channel): the same whichever pixels are rendered.
    const std::uint32_t state = hash3(static_cast<std::int64_t>(i), 0, options.seed);
    const float vig = m.vignette[i];
    for (int c = 0; c < 3; ++c) {
      const float l = m.light[3 * i + c];
      const float v = l * gain[c] * vig;
      const float cv = v >= 0.0f ? std::min(v, 1.0f) : 0.0f;  // NaN too: black
      const float enc = linear ? cv * 255.0f : m.encode[static_cast<std::size_t>(cv * kSteps)];
      const float sigma = m.sigma[static_cast<std::size_t>(enc)];
      const float noise = sigma * gauss[(state >> (10 * c)) & 1023u];
      rgb[3 * i + c] = static_cast<std::uint8_t>(std::clamp(enc + noise + 0.5f, 0.0f, 255.0f));
    }
  }
  if (stats != nullptr) {
    // What the camera meters: a grid of every 8th pixel, before its edges and blur.
    stats->mean_rgb = grid_sum / std::max(grid_count, 1);
    stats->mean_luminance =
        0.2126 * stats->mean_rgb.x() + 0.7152 * stats->mean_rgb.y() + 0.0722 * stats->mean_rgb.z();
  }
}

void renderRgb(const Scene& scene, const PlacedCamera& camera, const RenderOptions& options,
               std::vector<std::uint8_t>& rgb, std::vector<std::uint8_t>* labels,
               const std::vector<std::string>& class_names) {
  Renderer(camera.model()).render(scene, camera, options, rgb, labels, class_names);
}

CameraResponse settledCamera(Renderer& renderer, const Scene& scene, const PlacedCamera& camera,
                             const RenderOptions& probe, const FloorLighting* lighting,
                             const CameraResponseOptions& options) {
  RenderStats stats;
  std::vector<std::uint8_t> rgb;
  renderer.render(scene, camera, probe, rgb, nullptr, {}, lighting, &stats);
  CameraResponse response(options);
  response.update(stats, 0.0);
  return response;
}

Status CameraResponseOptions::validate() const {
  if (!(target_luminance > 0 && target_luminance < 1))
    return Error{"camera response: target_luminance must be in (0, 1)"};
  if (!(exposure_time_constant_s >= 0 && white_balance_time_constant_s >= 0 &&
        std::isfinite(exposure_time_constant_s) && std::isfinite(white_balance_time_constant_s)))
    return Error{"camera response: time constants must be finite and >= 0"};
  if (!(min_exposure > 0 && max_exposure >= min_exposure && max_exposure < 100))
    return Error{"camera response: need 0 < min_exposure <= max_exposure < 100"};
  return okStatus();
}

CameraResponse::CameraResponse(const CameraResponseOptions& options) : options_(options) {}

void CameraResponse::apply(RenderOptions& o) const {
  if (options_.auto_exposure) o.exposure = exposure_;
  if (options_.auto_white_balance) o.white_balance = white_balance_;
}

void CameraResponse::update(const RenderStats& stats, double dt_s) {
  if (!(stats.mean_luminance > 1e-6)) return;  // a black frame says nothing
  const double want = std::clamp(options_.target_luminance / stats.mean_luminance,
                                 options_.min_exposure, options_.max_exposure);
  // Grey world along the black-body locus only: the red/blue balance that makes
  // the frame's mean neutral (a warm or cool light), not green/magenta (which
  // a frame full of green carpet would turn every white into).
  const double k =
      std::clamp(std::sqrt(stats.mean_rgb.z() / std::max(stats.mean_rgb.x(), 1e-6)), 0.5, 2.0);
  Eigen::Vector3d wb(k, 1.0, 1.0 / k);
  wb /= 0.2126 * wb.x() + 0.7152 * wb.y() + 0.0722 * wb.z();
  auto step = [&](double tau) {
    return !converged_ || tau <= 0 ? 1.0 : 1.0 - std::exp(-std::max(0.0, dt_s) / tau);
  };
  const double ae = step(options_.exposure_time_constant_s);
  const double aw = step(options_.white_balance_time_constant_s);
  // Exposure moves in log space, as a camera's steps do.
  exposure_ = std::exp(std::log(exposure_) + ae * (std::log(want) - std::log(exposure_)));
  white_balance_ += aw * (wb - white_balance_);
  converged_ = true;
}

Status LightChangeOptions::validate() const {
  if (!(min_interval_s > 0 && max_interval_s >= min_interval_s && std::isfinite(max_interval_s)))
    return Error{"light changes: need 0 < min_interval_s <= max_interval_s"};
  if (!(min_factor > 0 && max_factor >= min_factor && max_factor < 100))
    return Error{"light changes: need 0 < min_factor <= max_factor < 100"};
  if (!(transition_s >= 0 && std::isfinite(transition_s)))
    return Error{"light changes: transition_s must be finite and >= 0"};
  return okStatus();
}

LightSchedule::LightSchedule(const LightChangeOptions& options, unsigned seed, double seconds)
    : transition_s_(options.transition_s) {
  if (!options.enabled) return;
  std::mt19937 rng(seed * 7919u + 13u);
  std::uniform_real_distribution<double> gap(options.min_interval_s, options.max_interval_s),
      level(options.min_factor, options.max_factor);
  double t = gap(rng), current = 1.0;
  // At most one change per min_interval_s: bounded however long the run.
  while (t < seconds && changes_.size() < 100000) {
    const double next = level(rng);
    changes_.push_back({t, current, next});
    current = next;
    t += gap(rng);
  }
}

double LightSchedule::factor(double t_s) const {
  // The last change at or before t_s.
  const auto after = std::upper_bound(changes_.begin(), changes_.end(), t_s,
                                      [](double t, const Change& c) { return t < c.t_s; });
  if (after == changes_.begin()) return 1.0;
  const Change& c = *(after - 1);
  const double x = transition_s_ > 0 ? std::min(1.0, (t_s - c.t_s) / transition_s_) : 1.0;
  return c.from + (c.to - c.from) * x * x * (3 - 2 * x);
}

std::vector<std::uint8_t> rgbToYuyv(const std::vector<std::uint8_t>& rgb, int width, int height) {
  std::vector<std::uint8_t> out;
  rgbToYuyv(rgb, width, height, out);
  return out;
}

void rgbToYuyv(const std::vector<std::uint8_t>& rgb, int width, int height,
               std::vector<std::uint8_t>& out) {
  out.resize(static_cast<std::size_t>(width) * height * 2);
  rgbToYuv422(rgb.data(), width, height, PixelFormat::kYuyv, out.data());
}

}  // namespace vsonar::sim
